"""Stride adaptation (adaptation.py, A1-A4) alone, then in the gait planner (a swing keeps the
height it started with) and the planner's core (what needs posture control)."""
import math

from hexapod_description.robot import LEGS, load_robot
from hexapod_gait_planner.adaptation import AdaptationParams, StrideAdaptation
from hexapod_gait_planner.core import PlannerCore
from hexapod_gait_planner.gait import GaitParams, GaitPlanner, SWING
import numpy as np
import pytest

ROBOT = load_robot(None)
FEET = np.array([ROBOT.standing_foot(leg) for leg in LEGS])


def _swing_then_stance(a: StrideAdaptation, leg: str, foothold_z: float, foot_z: float,
                       dt: float = 0.05) -> None:
    """One tick of `leg` swinging to a foothold at foothold_z, the next standing at foot_z."""
    k = LEGS.index(leg)
    hold = FEET[k].copy()
    hold[2] = foothold_z
    a.update(dt, FEET, {leg: hold})
    feet = FEET.copy()
    feet[k, 2] = foot_z
    a.update(dt, feet, {})


def test_a_touchdown_above_its_foothold_is_the_relief_remembered_and_forgotten():
    p = AdaptationParams(relief_memory=10.0, relief_deadband=0.01, step_height_gain=0.5,
                         max_step_rise=0.03, body_rise_gain=1.0, max_body_rise=0.02)
    a = StrideAdaptation(p)
    _swing_then_stance(a, 'lf', -0.10, -0.06)          # an early touchdown 4 cm high (A1)
    assert a.touchdowns == 1
    assert a.relief == pytest.approx(0.04, abs=1e-12)     # (A2): the touchdown, undecayed
    assert a.step_rise == pytest.approx(0.5 * (a.relief - 0.01))                  # (A3)
    assert a.body_rise == 0.02                          # (A4) at its bound
    before = a.relief
    _swing_then_stance(a, 'rm', -0.10, -0.11)          # 1 cm low: less, the peak stays
    assert a.touchdowns == 2 and a.relief < before and a.relief > 0.039
    for _ in range(200):                                # 10 s of stance: e^-1 of it
        a.update(0.05, FEET, {})
    assert a.relief == pytest.approx(before * math.exp(-10.1 / 10.0), rel=1e-9)
    a.relief = 0.009                                    # within the dead band: nothing
    assert a.step_rise == 0.0 and a.body_rise == 0.0


def test_only_a_swing_that_ended_reads_the_ground():
    """A leg in stance throughout, or still swinging, gives no reading; a swing that ends
    reads its own foothold, not the one another leg swung to."""
    a = StrideAdaptation(AdaptationParams())
    for _ in range(5):
        a.update(0.05, FEET + [0, 0, 0.05], {})
    hold = FEET[0].copy()
    a.update(0.05, FEET, {'lf': hold})
    a.update(0.05, FEET, {'lf': hold})
    assert a.touchdowns == 0 and a.relief == 0.0
    feet = FEET.copy()
    feet[3, 2] += 0.05                                  # another leg's foot: not lf's
    a.update(0.05, feet, {})
    assert a.touchdowns == 1 and a.relief == 0.0
    a.update(0.05, FEET, {'lf': hold})
    a.forget()                                          # the gait restarted mid-swing
    a.update(0.05, feet + [0, 0, 0.08], {})
    assert a.touchdowns == 1 and a.relief == 0.0


@pytest.mark.parametrize('bad', [dict(relief_memory=0.0), dict(max_body_rise=0.05),
                                 dict(step_height_gain=float('nan')),
                                 dict(relief_deadband=-0.01)])
def test_out_of_range_parameters_are_refused_by_name(bad):
    with pytest.raises(ValueError, match=next(iter(bad))):
        StrideAdaptation(AdaptationParams(**bad))
    with pytest.raises(ValueError, match='dt'):
        StrideAdaptation(AdaptationParams()).update(-0.05, FEET, {})


def _apex(planner: GaitPlanner, leg: str, t0: float, t1: float) -> float:
    """The highest z of `leg`'s targets over [t0, t1) in 10 ms steps."""
    return max(planner.target(leg, t).position[2] for t in np.arange(t0, t1, 0.01))


def test_a_swing_keeps_the_height_it_started_with_and_the_next_lifts_more():
    params = GaitParams(swing_period=1.0, stance_period=1.0, step_height=0.06,
                        stroke=0.015, start_time=0.0)
    home = {leg: ROBOT.standing_foot(leg) for leg in LEGS}
    plain, raised = GaitPlanner(params, home), GaitPlanner(params, home)
    leg = next(leg for leg in LEGS if plain.target(leg, 0.0).phase == SWING)
    plain.target(leg, 0.0), raised.target(leg, 0.0)
    raised.swing_rise = 0.02                            # mid-swing: this swing keeps 0.06
    for t in np.arange(0.01, 1.0, 0.01):
        a, b = plain.target(leg, t), raised.target(leg, t)
        assert np.array_equal(a.position, b.position) and a.step_height == b.step_height
    first = _apex(plain, leg, 2.0, 3.0)
    second = _apex(raised, leg, 2.0, 3.0)
    assert second - first == pytest.approx(0.02, abs=1e-3)
    assert raised.target(leg, 2.5).step_height == pytest.approx(0.08)


def test_the_core_refuses_what_needs_posture_control_and_takes_a_height_offset():
    for key, value in (('stride_adaptation', True), ('height_offset', 0.02)):
        with pytest.raises(ValueError, match=f'{key} needs posture_control'):
            PlannerCore(ROBOT, {key: value})
    core = PlannerCore(ROBOT, dict(posture_control=True, height_offset=0.02,
                                   stride_adaptation=True))
    assert core.body.posture.reference.height == 0.02 and core.body.adaptation is not None
    assert PlannerCore(ROBOT, dict(posture_control=True)).body.adaptation is None


def test_a_stance_foot_beyond_reach_holds_the_body_twist():
    """The height loop's anti-windup: a raised torso over a foot in a pit would push the
    stance feet on down, past the leg's reach; with `hold` the twist is zero (and the
    footprint's yaw not moved), without it the loop drives on."""
    from hexapod_gait_planner.posture import PostureController, PostureParams
    feet, loads = FEET.copy(), [5.0] * 6
    for hold in (False, True):
        c = PostureController(PostureParams(), nominal_clearance=0.2)    # 9 cm too low
        twist = c.update(feet, loads, (1.0, 0.0, 0.0, 0.0), 0.05, hold=hold)
        assert (twist.vz == 0.0 and c.yaw == 0.0) if hold else twist.vz > 0.0


def test_a_foothold_the_leg_would_refuse_is_kept_at_the_edge_of_its_reach():
    """A walk plane tilted far from the body (a steep slope) put a swing's foothold 0.36 m
    below: a target the leg refuses (beyond l1 + l2 + l3 + 0.1 m of its mount). With the
    body controller's reach the foothold stops at that sphere, on the way to the plane's."""
    from hexapod_description.kinematics import hexapod_kinematics
    from hexapod_gait_planner.body import BodyController
    from hexapod_gait_planner.posture import PostureController, PostureParams
    params = GaitParams(swing_period=1.0, stance_period=1.0, step_height=0.06,
                        stroke=0.015, start_time=0.0)
    home = {leg: ROBOT.standing_foot(leg) for leg in LEGS}
    kin = hexapod_kinematics(ROBOT)
    for reach in (False, True):
        planner = GaitPlanner(params, home)
        if reach:
            BodyController(planner, kin, PostureController(PostureParams(), 0.1))
        planner.set_walk_plane(lambda x, y: -0.5)
        leg = next(leg for leg in LEGS if planner.target(leg, 0.0).phase == SWING)
        end = planner.target(leg, 0.5).phase_end
        far = float(np.linalg.norm(end - kin[leg].mount))
        assert (far == pytest.approx(kin[leg].target_radius - 1e-3) and end[2] > -0.5) \
            if reach else (end[2] == -0.5 and far > kin[leg].target_radius)
