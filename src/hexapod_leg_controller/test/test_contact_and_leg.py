"""Contact state machine and the leg controller core (no ROS)."""
from hexapod_description.kinematics import LegKinematics
from hexapod_description.robot import load_robot
from hexapod_leg_controller.contact import (ContactParams, ContactStateMachine, STANCE,
                                            SWING)
from hexapod_leg_controller.leg import LegController, LegParams, LegTick
import numpy as np
import pytest

ROBOT = load_robot()


def _swing(sm, forces, index=1):
    n = len(forces)
    return [sm.update(SWING, index, k / n, f) for k, f in enumerate(forces)]


def test_early_touchdown_at_the_threshold():
    sm = ContactStateMachine(ContactParams(force_threshold=1.0))
    ev = _swing(sm, [4.0, 0.0, 0.0, 0.9, 1.0, 1.01, 0.0, 3.0])
    assert [e.phase for e in ev] == [SWING] * 5 + [STANCE] * 3
    assert [e.touchdown_event for e in ev] == [False] * 5 + [True, False, False]
    assert all(e.early_touchdown for e in ev[5:])
    # a new planned stance ends the early-touchdown state
    e = sm.update(STANCE, 2, 0.0, 3.0)
    assert e.phase == STANCE and not e.early_touchdown


def test_load_left_at_lift_off_is_not_a_touchdown():
    sm = ContactStateMachine(ContactParams())
    ev = _swing(sm, [4.0, 3.0, 2.0])
    assert all(e.phase == SWING for e in ev)


def test_first_swing_tick_load_predates_lift_off():
    # unloaded on the first tick (e.g. a robot just placed on the ground), then loaded
    sm = ContactStateMachine(ContactParams())
    ev = _swing(sm, [0.0, 2.0, 2.0, 0.0, 2.0])
    assert [e.touchdown_event for e in ev] == [False, False, False, False, True]


def test_no_reaction_when_adaptive_is_off():
    sm = ContactStateMachine(ContactParams(), adaptive=False)
    ev = _swing(sm, [0.0, 5.0, 5.0])
    assert all(e.phase == SWING and not e.early_touchdown for e in ev)
    assert ev[1].contact          # the contact is still reported


def test_hysteresis_and_min_progress():
    sm = ContactStateMachine(ContactParams(force_threshold=1.0, hysteresis=0.5,
                                           min_swing_progress=0.5))
    # unloaded only below 0.5 N; touchdown only from half the swing
    ev = _swing(sm, [2.0, 0.7, 0.4, 2.0, 0.0, 0.0, 1.5, 0.0])
    assert [e.touchdown_event for e in ev] == [False] * 6 + [True, False]
    with pytest.raises(ValueError):
        ContactParams(force_threshold=1.0, hysteresis=1.5).validate()


def _leg(adaptive=True, **kw):
    return LegController(LegKinematics(ROBOT, 'lm'), LegParams(adaptive=adaptive, **kw), 0.05)


def test_early_touchdown_holds_the_touchdown_height_and_moves_with_stance():
    leg = _leg()
    home = ROBOT.standing_foot('lm')
    v = np.array([-0.015, 0.0, 0.0])
    # 20 ticks of a planned swing whose foot descends linearly from 0.04 to 0 above home
    kin = LegKinematics(ROBOT, 'lm')
    outs = []
    for k in range(20):
        pos = home + np.array([0.0, 0.0, 0.04 * (1 - k / 19)])
        force = [0, 0, 3.0] if k == 0 else ([0, 0, 0.2] if k < 12 else [0, 0, 4.0])
        # the measured foot lags 5 mm above the command (servo lag)
        joints = kin.ik(pos + [0, 0, 0.005]).angles
        outs.append(leg.step(LegTick(k * 0.05, SWING, k / 20, 1, pos, v), force, joints))
    td = [o.touchdown_event for o in outs].index(True)
    assert td == 12
    # the foot stops at its measured touchdown point, not at the lagging command
    z_td = home[2] + 0.04 * (1 - 12 / 19) + 0.005
    np.testing.assert_allclose(outs[td].commanded_position - [0, 0, outs[td].impedance_offset],
                               home + [0, 0, z_td - home[2]], atol=1e-9)
    for o in outs[td:]:
        assert o.phase == STANCE and o.early_touchdown
        assert o.commanded_position[2] - o.impedance_offset == pytest.approx(z_td, abs=1e-12)
    dx = outs[-1].commanded_position[0] - outs[td].commanded_position[0]
    assert dx == pytest.approx(-0.015 * 0.05 * (19 - td))
    # the impedance gives way upwards under load, by N / K
    k = 0.4491 * 300.0 ** 2
    assert outs[-1].impedance_offset == pytest.approx(4.0 / k, rel=1e-3)
    # the stance that follows keeps the touchdown height
    o = leg.step(LegTick(1.0, STANCE, 0.0, 2, home, v), [0, 0, 4.0], joints)
    assert o.commanded_position[2] - o.impedance_offset == pytest.approx(z_td, abs=1e-9)
    assert not o.early_touchdown


def test_non_adaptive_leg_follows_the_nominal_trajectory():
    leg = _leg(adaptive=False)
    home = ROBOT.standing_foot('lm')
    for k in range(10):
        pos = home + np.array([0.0, 0.0, 0.02])
        o = leg.step(LegTick(k * 0.05, SWING, k / 10, 1, pos, np.zeros(3)), [0, 0, 5.0],
                     [0, 0, -1.5])
        np.testing.assert_allclose(o.commanded_position, pos)
        assert o.impedance_offset == 0.0 and not o.early_touchdown


def test_ground_search_descends_by_a_bounded_depth():
    leg = _leg(ground_search_depth=0.01, ground_search_speed=0.05)
    home = ROBOT.standing_foot('lm')
    outs = [leg.step(LegTick(k * 0.05, STANCE, k / 20, 2, home, np.zeros(3)), [0, 0, 0.0],
                     [0, 0, -1.5]) for k in range(20)]
    dz = [o.reactive_offset[2] for o in outs]
    assert min(dz) == pytest.approx(-0.01)
    assert all(b <= a + 1e-15 for a, b in zip(dz, dz[1:]))


def test_unreachable_command_is_flagged_not_nan():
    leg = _leg(adaptive=False)
    kin = LegKinematics(ROBOT, 'lm')
    out = kin.mount + np.array([0.0, 1.0, -0.5]) / np.hypot(1.0, 0.5) * (kin.l1 + kin.r_max +
                                                                         0.05)
    o = leg.step(LegTick(0.0, STANCE, 0.0, 0, out, np.zeros(3)), [0, 0, 0], [0, 0, -1.5])
    assert not o.ik_reachable and np.isfinite(o.joint_targets).all()
    with pytest.raises(ValueError):
        leg.step(LegTick(0.05, STANCE, 0.0, 0, np.array([0.0, np.nan, -0.1]), np.zeros(3)),
                 [0, 0, 0], [0, 0, -1.5])


@pytest.mark.parametrize('tick,force,joints,words', [
    (dict(stance_velocity=[1e308, 0, 0]), None, None, 'stance velocity'),
    (dict(position=[1e3, 0, 0]), None, None, 'reach'),
    (dict(progress=1.5), None, None, 'phase progress'),
    (dict(position=[np.nan, 0, 0]), None, None, 'non-finite'),
    ({}, [0, 0, 1.7e308], None, 'foot force'),
    ({}, [0, np.inf, 0], None, 'non-finite'),
    ({}, None, [0, 1e9, 0], 'joint angle'),
])
def test_inputs_beyond_their_physical_range_are_refused_whole(tick, force, joints, words):
    leg = _leg()
    home = ROBOT.standing_foot('lm')
    kin = LegKinematics(ROBOT, 'lm')
    good = dict(time=0.0, phase=SWING, progress=0.5, index=1, position=home,
                stance_velocity=np.array([-0.015, 0.0, 0.0]))
    t = LegTick(**{**good, **{k: np.asarray(v, float) if isinstance(v, list) else v
                              for k, v in tick.items()}})
    f = np.array([0.0, 0.0, 0.5]) if force is None else np.asarray(force, float)
    q = kin.ik(home).angles if joints is None else np.asarray(joints, float)
    assert words in leg.input_problem(t, f, q)
    with pytest.raises(ValueError, match=words):
        leg.step(t, f, q)
    assert leg.input_problem(LegTick(**good), [0, 0, 0.5], kin.ik(home).angles) == ''


def test_an_early_touchdown_then_a_huge_stance_velocity_never_makes_a_non_finite_foot():
    # the case: after an early touchdown the foot moves on at the target's stance
    # velocity; 1e308 m/s is refused and leaves nothing behind: the next good tick's command
    # is exactly the one of a twin controller that never saw the refused tick (a refusal
    # that kept the huge velocity, or the refused tick's time, would move the foot)
    home = ROBOT.standing_foot('lm')
    kin = LegKinematics(ROBOT, 'lm')
    q = kin.ik(home).angles
    v = np.array([-0.015, 0.0, 0.0])
    leg, twin = _leg(), _leg()
    for c in (leg, twin):
        for k in range(2):      # unloaded swing ticks (the first one's load predates lift-off)
            c.step(LegTick(-0.1 + 0.05 * k, SWING, 0.3 + 0.1 * k, 1, home + [0, 0, 0.02], v),
                   [0, 0, 0.0], q)
        touched = c.step(LegTick(0.05, SWING, 0.5, 1, home + [0, 0, 0.01], v), [0, 0, 3.0], q)
        assert touched.early_touchdown
    with pytest.raises(ValueError, match='stance velocity'):
        leg.step(LegTick(0.1, SWING, 0.55, 1, home, np.array([1e308, 0, 0])), [0, 0, 3.0], q)
    out = leg.step(LegTick(0.15, SWING, 0.6, 1, home, v), [0, 0, 3.0], q)
    expected = twin.step(LegTick(0.15, SWING, 0.6, 1, home, v), [0, 0, 3.0], q)
    np.testing.assert_array_equal(out.commanded_position, expected.commanded_position)
    np.testing.assert_array_equal(out.joint_targets, expected.joint_targets)
    # and the foot carried on from where it touched at the stance velocity, 0.1 s later
    np.testing.assert_allclose(out.commanded_position[0],
                               touched.commanded_position[0] + v[0] * 0.1, atol=1e-9)
