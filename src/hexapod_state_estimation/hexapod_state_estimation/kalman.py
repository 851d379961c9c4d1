"""A linear Kalman filter: filterpy's KalmanFilter predict and update, the same numpy
operations in the same order, so the same numbers bit for bit (test/test_kalman.py holds it to
filterpy on random filters). Why not filterpy itself: importing it loads scipy.stats, 1.5 s of
every start of the node (a third of a composed graph's), for ten lines of arithmetic.

    predict  x = F x + B u,  P = F P F^T + Q
    update   y = z - H x,  S = H P H^T + R,  K = P H^T S^-1,  x = x + K y,
             P = (I - K H) P (I - K H)^T + K R K^T      (Joseph's form, as filterpy's)
"""
from __future__ import annotations

import numpy as np
from numpy import dot


class KalmanFilter:
    """State x (dim_x,) and covariance P (dim_x, dim_x); the model is given to each call."""

    def __init__(self, dim_x: int) -> None:
        self.x = np.zeros(dim_x)
        self.P = np.eye(dim_x)
        self._I = np.eye(dim_x)

    def predict(self, F: np.ndarray, B: np.ndarray, u: np.ndarray, Q: np.ndarray) -> None:
        self.x = dot(F, self.x) + dot(B, u)
        self.P = dot(dot(F, self.P), F.T) + Q

    def update(self, z: np.ndarray, H: np.ndarray, R: np.ndarray) -> None:
        y = z - dot(H, self.x)
        PHT = dot(self.P, H.T)
        K = dot(PHT, np.linalg.inv(dot(H, PHT) + R))
        self.x = self.x + dot(K, y)
        I_KH = self._I - dot(K, H)
        self.P = dot(dot(I_KH, self.P), I_KH.T) + dot(dot(K, R), K.T)
