"""The elevator reflex (elevator.py), alone and in a leg (no ROS): a swing foot pushed back
by an obstacle's side is lifted higher and its load is no touchdown; a landing is one as
before; off, the leg is the paper's."""
from hexapod_description.kinematics import LegKinematics
from hexapod_description.robot import load_robot, STANCE, SWING
from hexapod_leg_controller.elevator import ElevatorParams, ElevatorReflex, RISE
from hexapod_leg_controller.elevator import STRIKE_WINDOW
from hexapod_leg_controller.leg import LegController, LegParams, LegTick
import numpy as np
import pytest

ROBOT = load_robot()


def test_a_strike_lifts_the_rest_of_the_swing_once():
    r = ElevatorReflex(ElevatorParams(height=0.04, force=1.5))
    assert r.update(SWING, 1, 0.3, [-0.5, 0.0, 0.2]) == (0.0, False)     # below the force
    lift, strike = r.update(SWING, 1, 0.3, [-2.0, 0.5, 0.3])            # (E1)
    assert strike and lift == 0.0 and r.strikes == 1
    whole = 0.3 + (1 - 0.3) / RISE
    assert r.update(SWING, 1, whole, [0, 0, 0])[0] == pytest.approx(0.04)
    assert 0 < r.update(SWING, 1, 0.4, [0, 0, 0])[0] < 0.04
    r.update(SWING, 1, 0.6, [-3.0, 0.0, 0.0])                            # again: counted once
    assert r.strikes == 1
    assert r.update(STANCE, 2, 0.1, [-3.0, 0, 0]) == (0.0, False)       # not in stance
    assert r.update(SWING, 3, 0.5, [0, 0, 0]) == (0.0, False)            # a new swing


def test_a_landing_and_the_lift_off_are_no_strikes():
    r = ElevatorReflex(ElevatorParams(height=0.04))
    assert r.update(SWING, 1, 0.8, [-1.0, 0.5, 4.0]) == (0.0, False)     # mostly vertical
    early = STRIKE_WINDOW[0] / 2
    assert r.update(SWING, 3, early, [-4.0, 0, 0]) == (0.0, False)      # the lift-off's
    with pytest.raises(ValueError, match='elevator_height'):
        ElevatorParams(height=-0.01).validate()
    with pytest.raises(ValueError, match='elevator_force'):
        ElevatorParams(force=0.0).validate()


def _swing(leg, kin, force_at, ticks=20):
    """A planned swing 0.04 m above home, `force_at(k)`: the foot sensor's force (its frame)."""
    home = ROBOT.standing_foot('lm')
    out = []
    for k in range(ticks):
        pos = home + np.array([0.0, 0.0, 0.04])
        q = kin.ik(pos).angles
        out.append(leg.step(LegTick(k * 0.05, SWING, k / ticks, 1, pos, np.zeros(3)),
                            force_at(k, q), q))
    return out


def _pushed_back(kin):
    """From tick 6 to 9 the obstacle pushes the foot back (-x in base_link) with 3 N and up
    with 1.5 N (its friction): a load along the tibia above the threshold; then it is past."""
    def force(k, q):
        f_base = np.array([-3.0, 0.0, 1.5]) if 6 <= k <= 9 else np.zeros(3)
        return kin.foot_rotation(q).T @ f_base      # as the foot sensor reads it
    return force


def test_in_a_leg_a_strike_lifts_the_foot_and_is_no_touchdown():
    kin = LegKinematics(ROBOT, 'lm')
    params = dict(contact=LegParams().contact)
    on = _swing(LegController(kin, LegParams(elevator=ElevatorParams(0.04), **params), 0.05),
                kin, _pushed_back(kin))
    off = _swing(LegController(kin, LegParams(**params), 0.05), kin, _pushed_back(kin))
    assert not any(o.early_touchdown for o in on)             # the strike is no landing
    assert any(o.early_touchdown for o in off)                # the paper's stops against it
    lift = on[-1].commanded_position[2] - (ROBOT.standing_foot('lm')[2] + 0.04)
    assert lift == pytest.approx(0.04, abs=1e-9)


def test_off_the_leg_is_the_papers_bit_for_bit():
    kin = LegKinematics(ROBOT, 'lm')
    a = _swing(LegController(kin, LegParams(), 0.05), kin, _pushed_back(kin))
    b = _swing(LegController(kin, LegParams(elevator=ElevatorParams(0.0, 9.0)), 0.05), kin,
               _pushed_back(kin))
    for x, y in zip(a, b):
        assert np.array_equal(x.joint_targets, y.joint_targets) and \
            x.early_touchdown == y.early_touchdown
