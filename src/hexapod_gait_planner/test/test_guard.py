"""The tip-over guard (guard.py), the planner's halt and the body controller, without ROS."""
import math

import numpy as np
import pytest

from hexapod_description.kinematics import LegKinematics
from hexapod_description.robot import LEGS, load_robot
from hexapod_gait_planner.body import BodyController, Senses
from hexapod_gait_planner.gait import (GaitParams, GaitPlanner, HALT_LOWER, HALT_LOWER_TIME,
                                       HALT_SETTLE, STANCE, SWING)
from hexapod_gait_planner.guard import GuardParams, tilt_of, TipOverGuard
from hexapod_gait_planner.parameters import guard_params

ROBOT = load_robot()
HOME = {leg: ROBOT.standing_foot(leg) for leg in LEGS}


def quat(roll=0.0, pitch=0.0):
    cr, sr, cp, sp = math.cos(roll / 2), math.sin(roll / 2), math.cos(pitch / 2), \
        math.sin(pitch / 2)
    return (cp * cr, cp * sr, sp * cr, -sp * sr)


def test_tilt_is_the_angle_from_the_vertical():
    assert math.degrees(tilt_of(quat(math.radians(30), 0))) == pytest.approx(30)
    assert math.degrees(tilt_of(quat(0, math.radians(-45)))) == pytest.approx(45)
    assert math.degrees(tilt_of(quat(math.pi, 0))) == pytest.approx(180)


def test_the_guard_trips_once_on_tilt_or_on_a_tilt_rate_after_standing():
    g = TipOverGuard(GuardParams(max_tilt=math.radians(30), max_tilt_rate=2.0))
    # the drop onto the feet at the start: fast, but the torso never stood yet
    assert g.update(0.0, quat(), (3.0, 0.0, 0.0)) is None
    assert g.update(0.05, quat(0.1), (0.0, 0.0, 5.0)) is None     # yaw rate is no tilt
    trip = g.update(0.1, quat(0.1), (1.5, 1.5, 0.0))
    assert trip is not None and 'tilt rate' in trip.reason and trip.time == 0.1
    assert g.update(0.2, quat(), (0, 0, 0)) is trip                # and stays tripped
    g = TipOverGuard(GuardParams(max_tilt=math.radians(30)))
    assert g.update(1.0, quat(math.radians(29)), (0, 0, 0)) is None
    trip = g.update(1.1, quat(math.radians(20), math.radians(-25)), (0, 0, 0))
    assert trip.reason.startswith('tilt beyond 30 deg')
    assert 'roll 20.0 deg, pitch -25.0 deg' in trip.describe()


def test_guard_parameters_are_checked():
    with pytest.raises(ValueError, match='max_tilt'):
        guard_params({'guard_max_tilt': 0.0})
    with pytest.raises(ValueError, match='max_tilt_rate'):
        GuardParams(max_tilt_rate=float('inf')).validate()


def test_a_halted_planner_puts_its_feet_down_then_lowers_the_torso():
    planner = GaitPlanner(GaitParams(), HOME)
    t_halt = 2.3                       # tripod A mid-swing
    before = {leg: planner.target(leg, t_halt) for leg in LEGS}
    assert {before[leg].phase for leg in LEGS} == {SWING, STANCE}
    planner.halt(t_halt)
    track = {leg: [planner.target(leg, t_halt + k * 0.05) for k in range(61)]
             for leg in LEGS}
    for leg in LEGS:
        assert all(tg.phase == STANCE for tg in track[leg])
        assert len({tg.index for tg in track[leg]}) == 1 and \
            track[leg][0].index == before[leg].index + 1        # one new phase for the legs
        np.testing.assert_allclose(track[leg][0].position, before[leg].position, atol=1e-12)
        end = track[leg][-1].position
        np.testing.assert_allclose(end[:2], before[leg].position[:2], atol=1e-12)
        # down onto the stance height, then every foot raised by HALT_LOWER in base_link
        assert end[2] == pytest.approx(HOME[leg][2] + HALT_LOWER, abs=1e-6)
        steps = np.diff([tg.position[2] for tg in track[leg]])
        assert np.abs(steps).max() < 0.01
    assert HALT_SETTLE + HALT_LOWER_TIME < 3.0


def test_the_body_controller_halts_the_walk_and_then_corrects_nothing():
    planner = GaitPlanner(GaitParams(), HOME)
    kin = {leg: LegKinematics(ROBOT, leg) for leg in LEGS}
    body = BodyController(planner, kin, guard=TipOverGuard())
    joints = {leg: kin[leg].ik(HOME[leg]).angles for leg in LEGS}
    level = Senses(joints, [4.0] * 6, quat(), (0.0, 0.0, 0.0))
    body.step(1.0, 0.05, level)
    assert planner.halted_at is None
    body.step(1.05, 0.05, Senses(joints, [4.0] * 6, quat(math.radians(35)), (0, 0, 0)))
    assert planner.halted_at == 1.05 and body.trip.reason.startswith('tilt beyond')
    with pytest.raises(ValueError, match='non-finite'):
        body.step(1.1, 0.05, Senses(joints, [float('nan')] * 6, quat(), (0, 0, 0)))
    with pytest.raises(ValueError, match='unit quaternion'):
        body.step(1.1, 0.05, Senses(joints, [4.0] * 6, (2.0, 0, 0, 0), (0, 0, 0)))
