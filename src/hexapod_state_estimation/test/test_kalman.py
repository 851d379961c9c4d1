"""kalman.KalmanFilter is filterpy's KalmanFilter, bit for bit: the same predictions and
Joseph-form updates on random filters of the odometry's shape (x = [p, v], z = v)."""
from filterpy.kalman import KalmanFilter as Filterpy
from hexapod_state_estimation.kalman import KalmanFilter
import numpy as np


def test_the_same_numbers_as_filterpy_bit_for_bit():
    rng = np.random.default_rng(7)
    H = np.hstack([np.zeros((3, 3)), np.eye(3)])
    for trial in range(200):
        ours, theirs = KalmanFilter(6), Filterpy(dim_x=6, dim_z=3, dim_u=3)
        ours.x = theirs.x = rng.normal(size=6)
        a = rng.normal(size=(6, 6))
        ours.P = theirs.P = a @ a.T + np.eye(6) * 1e-3
        for k in range(20):
            T = rng.uniform(0.001, 0.1)
            eye = np.eye(3)
            F = np.block([[eye, T * eye], [np.zeros((3, 3)), eye]])
            B = np.vstack([T * T / 2 * eye, T * eye])
            Q = rng.uniform(0.01, 10.0) * B @ B.T
            u = rng.normal(size=3) if k % 2 else np.zeros(3)
            ours.predict(F, B, u, Q)
            theirs.F, theirs.B, theirs.Q = F, B, Q
            theirs.predict(u=u)
            if k % 3:
                z, R = rng.normal(size=3), rng.uniform(1e-6, 1.0) * eye
                ours.update(z, H, R)
                theirs.H = H
                theirs.update(z, R=R)
            assert ours.x.tobytes() == theirs.x.tobytes(), (trial, k)
            assert ours.P.tobytes() == theirs.P.tobytes(), (trial, k)
