"""The 100 Hz sinking of the campaigns, pinned without ROS or physics (issue 22.1,
docs/posture.md): the planner and six LegControllers on a quasi-static kinematic hexapod
(quasi_static.py) on flat ground, a foot sliding 24 mm off an edge while it stands (what
case 4's bag on rough:difficulty=0.5 seed 2 at 100 Hz shows at 4.6 s: rf off a 34 mm cell).

The paper's controller never restores what the slip took at 100 Hz: the body stays lower and
pitched (a neutral equilibrium: every touchdown latches where the ground is, relative to the
lowered body). At 20 Hz it comes back, because each touchdown is detected up to a tick late,
the foot having pushed on by one tick of its descent: a restoring push that a faster loop
loses. Posture control restores height and level at either rate.
"""
import math

import pytest

from hexapod_gait_planner.posture import PostureParams
from quasi_static import QuasiStaticHexapod

SLIP_AT, SLIP = 4.6, 0.024      # s, m


def after_slip(rate: float, posture=None) -> QuasiStaticHexapod:
    robot = QuasiStaticHexapod(rate=rate, posture=posture)
    robot.run_until(SLIP_AT)
    robot.slip('rf', SLIP)
    robot.run_until(30.0)
    return robot


def nominal(robot: QuasiStaticHexapod) -> float:
    return robot.log[0]['z']


def test_the_papers_controller_keeps_what_a_slip_took_at_100_hz():
    robot = after_slip(100.0)
    late = [e for e in robot.log if e['t'] > 14.0]
    sunk = [nominal(robot) - e['z'] for e in late]
    assert min(sunk) > 0.003                     # 3 mm or more lower, to the end
    assert min(math.degrees(abs(e['pitch'])) for e in late) > 0.5
    # and it is a standstill, not a recovery: cycle after cycle (2 s) the same height
    per_cycle = [nominal(robot) - e['z'] for e in late if abs(e['t'] % 2.0) < 1e-6]
    assert len(per_cycle) >= 7 and max(per_cycle) - min(per_cycle) < 2e-4


def test_at_20_hz_the_late_touchdown_pushes_it_back():
    robot = after_slip(20.0)
    assert abs(robot.log[-1]['z'] - nominal(robot)) < 5e-4


@pytest.mark.parametrize('rate', [20.0, 100.0])
def test_posture_control_restores_height_and_level_after_the_slip(rate):
    robot = after_slip(rate, PostureParams())
    worst = min(robot.log, key=lambda e: e['z'])
    assert nominal(robot) - worst['z'] > 0.001       # the slip did lower it
    end = robot.log[-1]
    assert abs(end['z'] - nominal(robot)) < 1e-3
    assert math.degrees(abs(end['pitch'])) < 0.2
