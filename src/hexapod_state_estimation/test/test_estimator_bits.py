"""The estimator's small functions compute with plain floats where the operation is the same
IEEE one as numpy's; here they are held, bit for bit, to the numpy formulas they replaced
(copied below as they were), on random inputs: rotations of every size, near-identity ones
(a tick's turn), stance sets of 1 to 6 feet. A difference means this platform's numpy sums or
rounds otherwise, and the estimate (and /odom) would change: then this fails."""
import math
import os

from hexapod_state_estimation import estimator as e
import numpy as np

N = int(os.environ.get('HEXAPOD_BITS_N', '5000'))


def so3_exp_before(w):
    angle = float(np.linalg.norm(w))
    k = e.skew(w)
    if angle < 1e-9:
        return np.eye(3) + k
    return (np.eye(3) + math.sin(angle) / angle * k
            + (1.0 - math.cos(angle)) / angle ** 2 * k @ k)


def so3_log_before(r):
    c = min(1.0, max(-1.0, (np.trace(r) - 1.0) / 2.0))
    angle = math.acos(c)
    v = np.array([r[2, 1] - r[1, 2], r[0, 2] - r[2, 0], r[1, 0] - r[0, 1]])
    if angle < 1e-9:
        return v / 2.0
    return v * (angle / (2.0 * math.sin(angle)))


def quat_matrix_before(q):
    w, x, y, z = np.asarray(q, float) / np.linalg.norm(q)
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def _same(a, b):
    a, b = np.asarray(a), np.asarray(b)
    return a.shape == b.shape and a.dtype == b.dtype and a.tobytes() == b.tobytes()


def _vectors(rng, n):
    """Rotation vectors from 1e-12 rad to 3 rad, and exact zeros in some components."""
    v = rng.standard_normal((n, 3)) * 10.0 ** rng.uniform(-12, 0.5, (n, 1))
    v[rng.random((n, 3)) < 0.05] = 0.0
    return v


def test_so3_exp_and_log_are_the_numpy_formulas_bit_for_bit():
    rng = np.random.default_rng(1)
    for w in _vectors(rng, N):
        r = so3_exp_before(w)
        assert _same(e.so3_exp(w), r), w.tolist()
        assert _same(e.so3_log(r), so3_log_before(r)), w.tolist()
        m = r + rng.standard_normal((3, 3)) * 1e-3      # not quite a rotation: a product's
        assert _same(e.so3_log(m), so3_log_before(m)), m.tolist()


def test_quat_matrix_and_cross_are_the_numpy_formulas_bit_for_bit():
    rng = np.random.default_rng(2)
    for q, a, b in zip(rng.standard_normal((N, 4)), rng.standard_normal((N, 3)),
                       rng.standard_normal((N, 3))):
        assert _same(e.quat_matrix(q), quat_matrix_before(q)), q.tolist()
        assert _same(e.cross(a, b), np.cross(a, b)), (a.tolist(), b.tolist())
        assert _same(e.cross(a, [0.0, 0.0, 1.0]), np.cross(a, [0.0, 0.0, 1.0]))


def test_slip_test_is_numpys_median_and_norm():
    rng = np.random.default_rng(3)
    for _ in range(N):
        n = int(rng.integers(1, 7))
        d = rng.standard_normal((n, 3)) * 0.003
        if rng.random() < 0.2:
            d[int(rng.integers(n))] = d[0]        # ties
        tolerance = float(rng.uniform(0.0, 0.006))
        want = np.linalg.norm(d - np.median(d, axis=0), axis=1)
        if rng.random() < 0.2:
            tolerance = float(want[int(rng.integers(n))])     # on the edge
        assert e._far_from_median(d.tolist(), tolerance) == list(want > tolerance)
