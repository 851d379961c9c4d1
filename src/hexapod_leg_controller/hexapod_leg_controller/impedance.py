"""Virtual mass-spring-damper of a foot (eqs. 6-8), discretised exactly; numpy, no ROS.

    -F_z(t) = M z''(t) + D z'(t) + K z(t)                               (6)
    omega_n = sqrt(K / M)                                               (7)
    zeta = D / (2 omega_n M)                                            (8)

With state x = [z, z'] and F_z held over each sample (zero-order hold), x[k+1] = Ad x[k] +
Bd F_z[k] with Ad = exp(A dt), Bd = int_0^dt exp(A s) ds B: the exact sampled response of the
continuous system, stable for any omega_n * dt (at 20 Hz, omega_n = 300 gives omega_n dt = 15,
where explicit Euler diverges). The steady state under a constant F_z is z = -F_z / K.
"""
from __future__ import annotations

import math
from typing import Tuple

import numpy as np


def expm(a: np.ndarray) -> np.ndarray:
    """Matrix exponential by scaling and squaring of a Taylor series (small matrices)."""
    a = np.asarray(a, float)
    norm = np.linalg.norm(a, np.inf)
    s = max(0, int(math.ceil(math.log2(norm / 0.25))) if norm > 0.25 else 0)
    x = a / (2 ** s)
    result, term = np.eye(len(a)), np.eye(len(a))
    for k in range(1, 20):
        term = term @ x / k
        result = result + term
    for _ in range(s):
        result = result @ result
    return result


def mass_spring_damper(mass: float, omega_n: float, zeta: float) -> Tuple[float, float]:
    """(K, D) from M, omega_n, zeta: K = M omega_n^2 (7), D = 2 zeta omega_n M (8)."""
    return mass * omega_n ** 2, 2.0 * zeta * omega_n * mass


class ImpedanceFilter:
    """Eq. (6) for one foot's normal axis, sampled at dt with a zero-order hold on F_z."""

    def __init__(self, mass: float, omega_n: float, zeta: float, dt: float) -> None:
        for name, v in (('mass', mass), ('omega_n', omega_n), ('dt', dt)):
            if not (math.isfinite(v) and v > 0):
                raise ValueError(f'impedance {name} must be a finite number > 0, got {v}')
        if not (math.isfinite(zeta) and zeta >= 0):
            raise ValueError(f'impedance zeta must be a finite number >= 0, got {zeta}')
        self.mass, self.omega_n, self.zeta, self.dt = mass, omega_n, zeta, dt
        self.stiffness, self.damping = mass_spring_damper(mass, omega_n, zeta)
        a = np.array([[0.0, 1.0], [-self.stiffness / mass, -self.damping / mass]])
        b = np.array([0.0, -1.0 / mass])
        aug = np.zeros((3, 3))
        aug[:2, :2], aug[:2, 2] = a * dt, b * dt
        e = expm(aug)
        self.ad, self.bd = e[:2, :2], e[:2, 2]
        self.state = np.zeros(2)

    def reset(self) -> None:
        self.state = np.zeros(2)

    @property
    def z(self) -> float:
        return float(self.state[0])

    def step(self, force_z: float) -> float:
        """Advance one sample with F_z (N) held; returns z (m). Non-finite F_z raises."""
        if not math.isfinite(force_z):
            raise ValueError(f'impedance input force must be finite, got {force_z}')
        self.state = self.ad @ self.state + self.bd * force_z
        return self.z
