"""The swing's control points are numpy's element operations done in plain floats; here they
are held, bit for bit, to the numpy formula they replaced (copied below as it was), and the
Bezier curve with its cached binomials to the one that computed them each time."""
import math
import os

from hexapod_gait_planner.gait import bezier, swing_control_points
import numpy as np

N = int(os.environ.get('HEXAPOD_BITS_N', '5000'))


def swing_control_points_before(lift_off, touchdown, step_height, stance_velocity,
                                swing_period):
    p0, p5 = np.asarray(lift_off, float), np.asarray(touchdown, float)
    v = np.asarray(stance_velocity, float) * swing_period / 5.0
    v = np.array([v[0], v[1], 0.0])
    up = np.array([0.0, 0.0, 1.6 * step_height])
    return np.stack([p0, p0 + v, p0 + up, p5 + up, p5 - v, p5])


def bezier_before(points, s):
    n = len(points) - 1
    w = np.array([math.comb(n, i) * s ** i * (1 - s) ** (n - i) for i in range(n + 1)])
    return w @ points


def test_swing_control_points_and_curve_are_the_numpy_formulas_bit_for_bit():
    rng = np.random.default_rng(1)
    for _ in range(N):
        p0, p5, v = rng.standard_normal((3, 3)) * 0.1
        v[rng.random(3) < 0.1] = 0.0
        h, period, s = rng.uniform(0.0, 0.1), rng.uniform(0.1, 2.0), rng.uniform(0.0, 1.0)
        if rng.random() < 0.05:
            s = float(rng.integers(2))
        want = swing_control_points_before(p0, p5, h, v, period)
        got = swing_control_points(p0, p5, h, v, period)
        assert got.dtype == want.dtype and got.tobytes() == want.tobytes()
        assert bezier(got, s).tobytes() == bezier_before(want, s).tobytes()
