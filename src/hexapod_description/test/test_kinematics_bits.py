"""The one-leg paths of LegKinematics (ik, fk, foot_rotation of one (3,) input: what a leg's
tick and the estimator call) compute with plain floats where the operation is the same IEEE
one; here they are held, bit for bit, to the numpy formulas they replaced (copied below as
they were), on random inputs across and beyond the workspace and the joint ranges. A
difference means the platform's numpy and libm disagree (e.g. a SIMD arccos), and the plain
floats would change Table 1's runs: then this fails."""
import math
import os

from hexapod_description.kinematics import LegKinematics
from hexapod_description.robot import LEGS, load_robot
import numpy as np
import pytest

N = int(os.environ.get('HEXAPOD_BITS_N', '2000'))     # inputs per leg and function (x 6 legs)


def _clip(x, lo, hi):
    return np.float64(min(max(x, lo), hi))


def _rot(a, axis):
    c, s = np.cos(a), np.sin(a)
    z, o = np.zeros_like(a), np.ones_like(a)
    rows = ([[c, -s, z], [s, c, z], [z, z, o]] if axis == 'z' else
            [[c, z, s], [z, o, z], [-s, z, c]])
    return np.stack([np.stack(r, -1) for r in rows], -2)


def ik_before(kin, p):
    """LegKinematics._ik_one as it was: numpy scalars throughout."""
    q = kin.to_tc(p)
    theta1 = np.arctan2(q[1], q[0])
    d = np.hypot(q[0], q[1]) - kin.l1
    dz = q[2]
    r = np.hypot(d, dz)
    out = bool(r > kin.r_max + 1e-9 or r < kin.r_min - 1e-9)
    r_c = _clip(r, kin.r_min * (1 + 1e-9), kin.r_max * (1 - 1e-9))
    l2, l3 = kin.l2, kin.l3
    theta2 = (np.arccos(_clip((-l3 ** 2 + l2 ** 2 + r_c ** 2) / (2 * l2 * r_c), -1, 1))
              + np.arctan2(dz, d))
    theta3 = -np.pi + np.arccos(_clip((-r_c ** 2 + l2 ** 2 + l3 ** 2) / (2 * l2 * l3), -1, 1))
    angles = np.array([theta1, theta2, theta3])
    clamped = np.clip(angles, kin.lower, kin.upper)
    return clamped, out, bool((clamped != angles).any())


def fk_before(kin, angles):
    a = np.asarray(angles, dtype=float)
    t1, t2, t3 = a[..., 0], a[..., 1], a[..., 2]
    rho = kin.l1 + kin.l2 * np.cos(t2) + kin.l3 * np.cos(t2 + t3)
    z = kin.l2 * np.sin(t2) + kin.l3 * np.sin(t2 + t3)
    return kin.from_tc(np.stack([rho * np.cos(t1), rho * np.sin(t1), z], axis=-1))


def foot_rotation_before(kin, angles):
    a = np.asarray(angles, dtype=float)
    r_tibia = _rot(kin.mount_angle + a[..., 0], 'z') @ _rot(-(a[..., 1] + a[..., 2]), 'y')
    return r_tibia @ _rot(np.full(a.shape[:-1], -np.pi / 2), 'y')


def _same(a, b):
    return np.asarray(a).tobytes() == np.asarray(b).tobytes()


@pytest.fixture(scope='module')
def legs():
    robot = load_robot()
    return [LegKinematics(robot, leg) for leg in LEGS]


def _angles(rng, kin):
    """Joint angles across each range and a little beyond (a reading can be)."""
    span = kin.upper - kin.lower
    return rng.uniform(kin.lower - 0.1 * span, kin.upper + 0.1 * span, (N, 3))


def test_one_leg_ik_is_the_numpy_formulas_bit_for_bit(legs):
    rng = np.random.default_rng(1)
    for kin in legs:
        reach = kin.l1 + kin.r_max
        # around the mount, out of reach and too near included; and on the workspace's shell
        points = kin.mount + rng.uniform(-1.2 * reach, 1.2 * reach, (N, 3))
        shell = np.array([kin.fk(a) for a in _angles(rng, kin)[: N // 4]])
        for p in np.concatenate([points, shell]):
            res = kin.ik(p)
            want, out, beyond = ik_before(kin, p)
            assert _same(res.angles, want) and bool(res.out_of_reach) == out and \
                bool(res.beyond_limits) == beyond, p.tolist()


def test_one_leg_fk_and_foot_frame_are_the_numpy_formulas_bit_for_bit(legs):
    rng = np.random.default_rng(2)
    for kin in legs:
        for a in _angles(rng, kin):
            assert _same(kin.fk(a), fk_before(kin, a)), a.tolist()
            assert _same(kin.foot_rotation(a), foot_rotation_before(kin, a)), a.tolist()


def test_plain_float_functions_are_numpys_of_one_float64():
    """The premise: libm's cos, sin, atan2, acos and pow(x, 2) are what numpy calls for one
    float64 here (numpy's hypot is not math.hypot, so it is kept)."""
    rng = np.random.default_rng(3)
    for x, y in rng.uniform(-4.0, 4.0, (N, 2)):
        fx, fy = np.float64(x), np.float64(y)
        assert float(np.cos(fx)) == math.cos(x) and float(np.sin(fx)) == math.sin(x)
        assert float(np.arctan2(fy, fx)) == math.atan2(y, x)
        assert float(fx ** 2) == x ** 2
        c = x / 4.0
        assert float(np.arccos(np.float64(c))) == math.acos(c)
