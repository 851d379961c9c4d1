"""Gait schedule and foot trajectories (no ROS)."""
import numpy as np
import pytest

from hexapod_description.robot import LEGS, load_robot, TRIPODS
from hexapod_gait_planner.gait import (bezier, GaitParams, GaitPlanner,
                                       GAITS, phase_of, STANCE, SWING, swing_control_points)

ROBOT = load_robot()
HOME = {leg: ROBOT.standing_foot(leg) for leg in LEGS}
PAPER = GaitParams()   # tripod, swing = stance = 1 s, step height 0.06, stroke 0.015


def bezier_derivative(points: np.ndarray, s: float) -> np.ndarray:
    """d/ds of the Bezier curve."""
    n = len(points) - 1
    return n * bezier(np.diff(points, axis=0), s)


def test_the_default_planner_walks_the_papers_tripod():
    """Measured from its targets, not read from its parameters: each leg swings 1 s and
    stands 1 s (Sect. 4), the swing's apex 0.06 m above its lift-off, each foothold one
    15 mm stroke ahead of the last (eq. 5), the legs swinging in the paper's two tripods."""
    planner = GaitPlanner(GaitParams(start_time=0.0), HOME)
    dt = 0.01
    track = {leg: [planner.target(leg, k * dt) for k in range(601)] for leg in LEGS}
    for leg in LEGS:
        phases = [t.phase for t in track[leg]]
        changes = [k for k in range(1, len(phases)) if phases[k] != phases[k - 1]]
        assert np.diff(changes) * dt == pytest.approx([1.0] * (len(changes) - 1))
        swings = [[t for t in track[leg] if t.phase == SWING and t.index == i]
                  for i in {t.index for t in track[leg] if t.phase == SWING}]
        full = [s for s in swings if len(s) == 100 and s[0].index >= 2]  # after a stance
        assert len(full) >= 2, leg
        for s in full:
            lift = s[0].position
            assert max(t.position[2] for t in s) - lift[2] == pytest.approx(0.06, abs=1e-4)
            assert s[-1].phase_end[0] - lift[0] == pytest.approx(0.015, abs=1e-9)
    swinging = {k: frozenset(leg for leg in LEGS if track[leg][k].phase == SWING)
                for k in range(0, 601, 10)}
    assert set(swinging.values()) == {frozenset(t) for t in TRIPODS}


def test_tripod_phase_offsets():
    for t in np.arange(0.0, 6.0, 0.05):
        a = {phase_of(PAPER, leg, t).phase for leg in TRIPODS[0]}
        b = {phase_of(PAPER, leg, t).phase for leg in TRIPODS[1]}
        assert len(a) == 1 and len(b) == 1 and a != b     # tripods in antiphase
    assert phase_of(PAPER, 'lf', 0.25).phase == SWING
    assert phase_of(PAPER, 'rf', 0.25).phase == STANCE
    assert phase_of(PAPER, 'rf', 1.25).phase == SWING
    assert phase_of(PAPER, 'lf', 1.25).progress == pytest.approx(0.25)


@pytest.mark.parametrize('gait,n_swing', [('tripod', 3), ('ripple', 2), ('wave', 1)])
def test_one_group_swings_at_a_time(gait, n_swing):
    p = GaitParams(gait=gait, stance_period=0.0)
    for t in np.arange(0.01, 3 * p.cycle, 0.05):
        swinging = [leg for leg in LEGS if phase_of(p, leg, t).phase == SWING]
        assert len(swinging) in (0, n_swing)
    # every leg swings once per cycle
    for leg in LEGS:
        n = sum(1 for t in np.arange(0.0, p.cycle, 0.01) if phase_of(p, leg, t).phase == SWING)
        assert n == pytest.approx(p.swing_period / 0.01, abs=1)


def test_phase_index_changes_exactly_at_phase_changes():
    prev = None
    for t in np.arange(0.0, 8.0, 0.05):
        ph = phase_of(PAPER, 'lm', t)
        if prev is not None:
            assert (ph.index != prev.index) == (ph.phase != prev.phase)
        prev = ph


def test_bezier_endpoints_apex_and_continuity():
    lift, touch = np.array([0.0, 0.2, -0.12]), np.array([0.015, 0.2, -0.12])
    v = np.array([-0.015, 0.0, 0.0])
    ctrl = swing_control_points(lift, touch, 0.06, v, 1.0)
    np.testing.assert_allclose(bezier(ctrl, 0.0), lift, atol=1e-15)
    np.testing.assert_allclose(bezier(ctrl, 1.0), touch, atol=1e-15)
    zs = [bezier(ctrl, s)[2] for s in np.linspace(0, 1, 1001)]
    assert max(zs) == pytest.approx(lift[2] + 0.06, abs=1e-12)
    assert int(np.argmax(zs)) == 500
    # velocity at lift-off and touchdown equals the stance velocity (C1 with eq. 5)
    np.testing.assert_allclose(bezier_derivative(ctrl, 0.0) / 1.0, v, atol=1e-12)
    np.testing.assert_allclose(bezier_derivative(ctrl, 1.0) / 1.0, v, atol=1e-12)


def test_stance_displacement_is_stroke_over_T_eq5():
    planner = GaitPlanner(PAPER, HOME)
    # rf stands during [2, 3) after its first swing [1, 2)
    pts = {}
    for t in np.arange(0.0, 3.0 + 1e-9, 0.05):
        tgt = planner.target('rf', t)
        pts[round(t, 2)] = tgt
    a, b = pts[2.0], pts[2.5]
    assert a.phase == STANCE and a.progress == pytest.approx(0.0)
    np.testing.assert_allclose(b.position - a.position, [-0.015 * 0.5, 0, 0], atol=1e-12)
    np.testing.assert_allclose(a.stance_velocity, [-0.015, 0, 0], atol=1e-12)
    np.testing.assert_allclose(a.position, HOME['rf'] + [0.0075, 0, 0], atol=1e-12)


def test_trajectories_are_continuous_through_phase_changes():
    planner = GaitPlanner(PAPER, HOME)
    dt = 0.001
    prev = {leg: planner.target(leg, 0.0).position for leg in LEGS}
    for k in range(1, 6001):
        for leg in LEGS:
            p = planner.target(leg, k * dt).position
            # 0.25 m/s: above the swing's peak speed (0.19 m/s), far below a jump
            assert np.linalg.norm(p - prev[leg]) < 0.25 * dt, (leg, k * dt)
            prev[leg] = p


def test_all_stance_feet_move_together():
    planner = GaitPlanner(PAPER, HOME)
    for t in np.arange(0.0, 6.0, 0.05):
        vs = [planner.target(leg, t).stance_velocity for leg in LEGS
              if phase_of(PAPER, leg, t).phase == STANCE]
        for v in vs:
            np.testing.assert_allclose(v, vs[0])


def test_cmd_velocity_turns_the_strokes():
    planner = GaitPlanner(PAPER, HOME)
    planner.set_body_velocity(0.0, 0.01, 0.0)
    # the command takes effect at each leg's next lift-off
    tgt = planner.target('lf', 0.0)
    np.testing.assert_allclose(tgt.stance_velocity, [0, -0.01, 0], atol=1e-12)
    planner.set_body_velocity(0.0, 0.0, 0.1)
    tgt = planner.target('rf', 1.0)
    h = HOME['rf']
    np.testing.assert_allclose(tgt.stance_velocity, -np.array([-0.1 * h[1], 0.1 * h[0], 0]))
    with pytest.raises(ValueError):
        planner.set_body_velocity(float('nan'), 0, 0)


@pytest.mark.parametrize('kw,match', [(dict(gait='gallop'), 'gait must be'),
                                      (dict(swing_period=0.0), 'swing_period'),
                                      (dict(step_height=-0.01), 'step_height'),
                                      (dict(stroke=float('nan')), 'stroke'),
                                      (dict(gait='wave', stance_period=2.0), 'stance_period')])
def test_invalid_params(kw, match):
    with pytest.raises(ValueError, match=match):
        GaitParams(**kw).validate()


def body_travel(params: GaitParams, duration: float, dt: float = 0.05) -> float:
    """How far the planner's stance feet carry the body (m): at every tick, minus the mean x
    motion of the feet in stance at both ends of it (eq. 5, in base_link)."""
    planner = GaitPlanner(params, HOME)
    prev = {leg: planner.target(leg, 0.0) for leg in LEGS}
    travelled = 0.0
    for k in range(1, int(round(duration / dt)) + 1):
        cur = {leg: planner.target(leg, k * dt) for leg in LEGS}
        # in stance at the tick's start (a foot that lifts off at its end is where its
        # stance ended: a swing starts at its lift-off point)
        stance = [leg for leg in LEGS if prev[leg].phase == STANCE]
        assert stance, f'no foot in stance over the tick at {k * dt:.2f} s'
        travelled -= np.mean([cur[leg].position[0] - prev[leg].position[0] for leg in stance])
        prev = cur
    return travelled


@pytest.mark.parametrize('gait', GAITS)
def test_the_stance_feet_carry_the_body_one_stroke_per_stance_in_every_gait(gait):
    # three cycles of targets: the body walks stroke / T_stance from start_time on (the paper's
    # 15 mm a second), whatever the gait; a stance foot that lagged, a stance that moved
    # the wrong way, or a gait with a moment without stance feet would not
    params = GaitParams(gait=gait, start_time=0.5, stance_period=0.0)    # 0: the gait's own
    duration = 3 * params.cycle
    expected = params.stroke / params.stance * (duration - params.start_time)
    assert body_travel(params, duration) == pytest.approx(expected, rel=1e-6)
    doubled = GaitParams(gait=gait, start_time=0.5, stance_period=0.0, stroke=2 * params.stroke)
    assert body_travel(doubled, duration) == pytest.approx(2 * expected, rel=1e-6)


def test_a_body_velocity_the_gait_cannot_step_is_refused_and_the_walk_goes_on():
    from hexapod_gait_planner.gait import MAX_STROKE
    planner = GaitPlanner(GaitParams(), HOME)
    before = planner.velocity
    too_fast = MAX_STROKE / planner.params.stance * 1.01
    for v in ((1e308, 0.0, 0.0), (0.0, 0.0, 1e6), (too_fast, 0.0, 0.0)):
        with pytest.raises(ValueError, match='stroke'):
            planner.set_body_velocity(*v)
        assert planner.velocity == before
    planner.set_body_velocity(MAX_STROKE / planner.params.stance * 0.99, 0.0, 0.0)


def _joint_steps(planner, legs_kin, t0, t1, dt):
    """Per tick, the largest joint angle change of any leg (IK of the targets), and the
    phases seen."""
    last, steps, track = {}, [], {leg: [] for leg in LEGS}
    for k in range(int(round((t1 - t0) / dt)) + 1):
        t = t0 + k * dt
        worst = 0.0
        for leg in LEGS:
            tgt = planner.target(leg, t)
            track[leg].append(tgt)
            q = legs_kin[leg].ik(tgt.position).angles
            if leg in last:
                worst = max(worst, float(np.abs(q - last[leg]).max()))
            last[leg] = q
        steps.append((t, worst))
    return steps, track


@pytest.mark.parametrize('start,then', [('tripod', 'ripple'), ('ripple', 'wave'),
                                        ('wave', 'tripod'), ('tripod', 'wave')])
def test_a_gait_change_at_run_time_is_phase_safe_and_smooth(start, then):
    """The switch waits for a moment every foot is on the ground, no foot is dropped (each
    keeps its position into the new schedule), the new gait's groups swing after it, and the
    largest joint step across the switch is within the normal steps of the two gaits (each
    walking at the same body speed: the switch keeps it)."""
    from hexapod_description.kinematics import LegKinematics
    kin = {leg: LegKinematics(ROBOT, leg) for leg in LEGS}
    dt = 0.05
    params = GaitParams(gait=start, stance_period=0.0, start_time=0.5)
    normal = max(w for _, w in _joint_steps(GaitPlanner(params, HOME), kin, 0, 12, dt)[0])
    speed = params.stroke / params.stance
    n = len(GAITS[then])
    other = GaitParams(gait=then, stance_period=0.0, start_time=0.5,
                       stroke=speed * (n - 1) * params.swing_period)
    normal = max(normal, max(w for _, w in _joint_steps(GaitPlanner(other, HOME), kin, 0, 12,
                                                        dt)[0]))
    planner = GaitPlanner(params, HOME)
    before, _ = _joint_steps(planner, kin, 0.0, 3.3, dt)
    at = planner.request_gait(then, 3.3)
    assert at >= 3.3
    # every foot on the ground at the switch: no leg is mid-swing in the old schedule
    probe = GaitPlanner(params, HOME)
    for leg in LEGS:
        ph = phase_of(params, leg, at)
        assert ph.phase == STANCE or ph.progress in (0.0, 1.0) or \
            phase_of(params, leg, at - 1e-9).phase == SWING and \
            phase_of(params, leg, at - 1e-9).progress > 0.999, (leg, ph)
    del probe
    after, track = _joint_steps(planner, kin, 3.3 + dt, at + 12.0, dt)
    assert max(w for _, w in after) <= normal + 1e-9
    assert planner.params.gait == then
    new = [k for k in range(len(track['lf'])) if 3.3 + dt * (k + 1) >= at - 1e-9]
    groups = {frozenset(leg for leg in LEGS if track[leg][k].phase == SWING)
              for k in new} - {frozenset()}
    assert groups == {frozenset(g) for g in GAITS[then]}
    indices = [t.index for t in track['lf']]
    assert all(b >= a for a, b in zip(indices, indices[1:]))   # phase indices keep counting


def test_a_gait_change_to_an_unknown_gait_is_refused():
    planner = GaitPlanner(PAPER, HOME)
    with pytest.raises(ValueError, match='gait must be one of tripod, ripple, wave'):
        planner.request_gait('gallop', 2.0)
    assert planner.switch is None
