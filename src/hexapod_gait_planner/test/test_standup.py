"""Standing up and sitting down (standup.py), without ROS."""
import numpy as np
import pytest

from hexapod_description.kinematics import LegKinematics
from hexapod_description.robot import LEGS, load_robot
from hexapod_gait_planner.standup import (LYING, SITTING_DOWN, STANDING_UP, StandSit,
                                          stand_up_waypoints, Transition, WALKING)

ROBOT = load_robot()
KIN = {leg: LegKinematics(ROBOT, leg) for leg in LEGS}
STANDING = np.array([ROBOT.standing_foot(leg) for leg in LEGS])
LYING_FEET = np.array([ROBOT.lying_foot(leg) for leg in LEGS])


def _joint_speeds(transition, t0, t1, dt=1e-3):
    q = np.array([[KIN[leg].ik(p).angles for leg, p in zip(LEGS, transition.at(t)[0])]
                  for t in np.arange(t0, t1, dt)])
    return np.abs(np.diff(q, axis=0)).max(axis=(1, 2)) / dt


@pytest.mark.parametrize('speed', [0.5, 1.0, 3.0])
def test_a_stand_up_keeps_every_joint_within_its_speed_limit(speed):
    limp = LYING_FEET + np.array([0.03, -0.02, 0.0])       # feet off their footholds
    tr = Transition(KIN, stand_up_waypoints(limp, STANDING), 0.0, speed)
    speeds = _joint_speeds(tr, 0.0, tr.end_time)
    assert speeds.max() <= speed * 1.02
    assert speeds.max() > speed * 0.8            # and it is not needlessly slow
    np.testing.assert_allclose(tr.at(tr.end_time)[0], STANDING, atol=1e-12)


def test_feet_are_placed_first_then_the_body_raised():
    limp = LYING_FEET + np.array([0.03, -0.02, 0.0])
    tr = Transition(KIN, stand_up_waypoints(limp, STANDING), 0.0, 1.0)
    place, raise_ = tr.moves
    mid = place.at(place.t0 + place.duration / 2)[0]
    np.testing.assert_allclose(mid[:, 2], limp[:, 2])       # placing: the height kept
    np.testing.assert_allclose(place.end[:, :2], STANDING[:, :2])
    mid = raise_.at(raise_.t0 + raise_.duration / 2)[0]
    np.testing.assert_allclose(mid[:, :2], STANDING[:, :2])  # raising: the footholds kept
    assert (mid[:, 2] < limp[:, 2]).all() and (mid[:, 2] > STANDING[:, 2]).all()


def test_the_modes_allow_what_they_should_and_say_why_not():
    ss = StandSit(KIN, STANDING, float(LYING_FEET[0, 2]), 1.0, lying=False)
    assert ss.mode == WALKING and ss.step(0.0, STANDING)[0] is None
    with pytest.raises(ValueError, match='walking: a stand-up starts from lying'):
        ss.stand_up(1.0, STANDING)
    ss.sit_down(1.0, after=0.5)
    assert ss.mode == SITTING_DOWN
    assert ss.step(1.2, STANDING)[0] is None            # the walk's feet going down first
    with pytest.raises(ValueError, match='sitting down: a sit-down starts from'):
        ss.sit_down(1.3)
    pos, vel, done = ss.step(1.5, STANDING)             # the sit-down begins
    assert pos is not None and not done
    t = 1.5
    while ss.mode == SITTING_DOWN:
        t += 0.05
        pos, vel, done = ss.step(t, STANDING)
    assert ss.mode == LYING and not done
    np.testing.assert_allclose(pos[:, 2], LYING_FEET[0, 2])
    end = ss.stand_up(t, pos)
    assert ss.mode == STANDING_UP and end > t
    while ss.mode == STANDING_UP:
        t += 0.05
        pos, vel, done = ss.step(t, pos)
    assert done and ss.mode == WALKING
    np.testing.assert_allclose(pos, STANDING, atol=1e-9)
    with pytest.raises(ValueError, match='max_joint_speed'):
        StandSit(KIN, STANDING, -0.1, 0.0, lying=True)
