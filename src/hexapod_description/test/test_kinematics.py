"""Paper's IK (eqs. 1-4) against FK; pure numpy, no ROS, no MuJoCo."""
import numpy as np
import pytest

from hexapod_description.kinematics import hexapod_kinematics, LegKinematics
from hexapod_description.robot import LEGS, load_robot

ROBOT = load_robot()
KIN = hexapod_kinematics(ROBOT)


def _sample_reachable(kin: LegKinematics, n: int, rng: np.random.Generator) -> np.ndarray:
    """Joint samples inside the limits, knee-up (theta3 <= 0), foot outside the coxa."""
    out = []
    while sum(len(o) for o in out) < n:
        a = rng.uniform(kin.lower, np.minimum(kin.upper, [np.inf, np.inf, -1e-3]),
                        size=(4 * n, 3))
        rho = kin.l2 * np.cos(a[:, 1]) + kin.l3 * np.cos(a[:, 1] + a[:, 2])
        out.append(a[rho > 5e-3])
    return np.concatenate(out)[:n]


@pytest.mark.parametrize('leg', LEGS)
def test_fk_of_ik_is_identity_on_1000_targets(leg):
    kin = KIN[leg]
    angles = _sample_reachable(kin, 1000, np.random.default_rng(1))
    targets = kin.fk(angles)
    res = kin.ik(targets)
    assert res.reachable.all(), res.reason()
    assert np.abs(kin.fk(res.angles) - targets).max() < 1e-6
    np.testing.assert_allclose(res.angles, angles, atol=1e-6)


def test_eq3_as_written_in_the_paper_for_feet_outside_the_coxa():
    kin = KIN['lm']
    rng = np.random.default_rng(2)
    p = kin.fk(_sample_reachable(kin, 200, rng))
    q = kin.to_tc(p)
    d = np.hypot(q[:, 0], q[:, 1]) - kin.l1
    r = np.hypot(d, q[:, 2])
    l2, l3 = kin.l2, kin.l3
    ctr_z, p_z = 0.0, q[:, 2]
    theta2_paper = (np.arccos((-l3 ** 2 + l2 ** 2 + r ** 2) / (2 * l2 * r))
                    - np.arcsin((ctr_z - p_z) / r))
    theta3_paper = -np.pi + np.arccos((-r ** 2 + l2 ** 2 + l3 ** 2) / (2 * l2 * l3))
    res = kin.ik(p)
    np.testing.assert_allclose(res.angles[:, 1], theta2_paper, atol=1e-9)
    np.testing.assert_allclose(res.angles[:, 2], theta3_paper, atol=1e-9)
    np.testing.assert_allclose(res.angles[:, 0], np.arctan2(q[:, 1], q[:, 0]), atol=1e-12)


def test_eq2_frame_change_round_trip():
    kin = KIN['rr']
    p = np.random.default_rng(3).normal(size=(50, 3))
    np.testing.assert_allclose(kin.from_tc(kin.to_tc(p)), p, atol=1e-12)
    np.testing.assert_allclose(kin.to_tc(kin.mount), 0.0, atol=1e-12)


@pytest.mark.parametrize('leg', LEGS)
def test_unreachable_targets_are_flagged_never_nan(leg):
    kin = KIN[leg]
    far = kin.mount + 1.0 * np.array([1.0, 1.0, -1.0])
    near = kin.from_tc(np.array([kin.l1 + 0.01, 0.0, 0.0]))   # inside |l2 - l3| of CTr
    behind = kin.from_tc(np.array([-0.15, 0.05, -0.05]))       # beyond the TC limits
    res = kin.ik(np.stack([far, near, behind, ROBOT.standing_foot(leg)]))
    assert np.isfinite(res.angles).all()
    assert list(res.reachable) == [False, False, False, True]
    assert bool(res.out_of_reach[0]) and bool(res.out_of_reach[1])
    assert bool(res.beyond_limits[2])
    assert 'outside the leg reach' in res.reason()
    # the nearest-reachable solution is within the limits and on the reach shell
    assert (res.angles >= kin.lower).all() and (res.angles <= kin.upper).all()
    q = kin.to_tc(kin.fk(res.angles[0]))
    r = np.hypot(np.hypot(q[0], q[1]) - kin.l1, q[2])
    assert r == pytest.approx(kin.r_max, rel=1e-6)


@pytest.mark.parametrize('bad', [np.nan, np.inf, -np.inf])
def test_non_finite_target_raises(bad):
    with pytest.raises(ValueError, match='not finite'):
        KIN['lf'].ik(np.array([0.2, bad, -0.1]))


def test_wrong_shape_raises():
    with pytest.raises(ValueError, match='shape'):
        KIN['lf'].ik(np.zeros(2))


def test_foot_rotation_is_a_rotation_with_z_up_the_tibia():
    kin = KIN['lf']
    angles = _sample_reachable(kin, 20, np.random.default_rng(4))
    rot = kin.foot_rotation(angles)
    np.testing.assert_allclose(rot @ np.swapaxes(rot, -1, -2), np.broadcast_to(np.eye(3),
                               rot.shape), atol=1e-12)
    # z of the foot frame points from the foot tip to the FTi joint
    tip = kin.fk(angles)
    l2 = kin.l2
    t1, t2 = angles[:, 0], angles[:, 1]
    fti = kin.from_tc(np.stack([(kin.l1 + l2 * np.cos(t2)) * np.cos(t1),
                                (kin.l1 + l2 * np.cos(t2)) * np.sin(t1), l2 * np.sin(t2)], 1))
    up = (fti - tip) / np.linalg.norm(fti - tip, axis=1, keepdims=True)
    np.testing.assert_allclose(rot[:, :, 2], up, atol=1e-9)


def test_standing_posture_matches_yaml():
    for leg in LEGS:
        res = KIN[leg].ik(ROBOT.standing_foot(leg))
        assert bool(res.reachable)
        np.testing.assert_allclose(res.angles, [0.0, 0.0, -np.pi / 2], atol=1e-9)


@pytest.mark.parametrize('leg', LEGS)
def test_ik_exactly_at_the_workspace_edges(leg):
    """A foot exactly at the outer sphere (leg stretched, r = l2 + l3) and the inner one
    (folded, r = |l2 - l3|) is within reach and FK(IK) returns it; 1 um beyond either it is
    flagged out of reach, the angles stay finite and place the foot on the edge."""
    kin = KIN[leg]
    checked = 0
    for r, beyond in ((kin.r_max, 1e-6), (kin.r_min, -1e-6)):
        for elev in (-0.6, 0.0, 0.4):                 # directions in the leg's plane (rad)
            def at(radius):
                return kin.from_tc([kin.l1 + radius * np.cos(elev), 0.0,
                                    radius * np.sin(elev)])
            on, off = kin.ik(at(r)), kin.ik(at(r + beyond))
            assert not bool(on.out_of_reach) and bool(off.out_of_reach)
            assert np.isfinite(on.angles).all() and np.isfinite(off.angles).all()
            if not bool(on.beyond_limits) and not bool(off.beyond_limits):
                np.testing.assert_allclose(kin.fk(on.angles), at(r), atol=1e-6)
                np.testing.assert_allclose(kin.fk(off.angles), at(r), atol=1e-6)
                checked += 1
    assert checked >= 2
