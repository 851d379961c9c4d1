"""Impedance filter of eq. (6) against the analytic second-order response."""
import math

import numpy as np
import pytest

from hexapod_leg_controller.impedance import expm, ImpedanceFilter

M = 0.4491


def analytic_step(t, force, omega_n, zeta):
    """z(t) of M z'' + D z' + K z = -F from rest (F a step at t = 0)."""
    k = M * omega_n ** 2
    z_inf = -force / k
    if zeta < 1:
        wd = omega_n * math.sqrt(1 - zeta ** 2)
        return z_inf * (1 - np.exp(-zeta * omega_n * t) * (
            np.cos(wd * t) + zeta * omega_n / wd * np.sin(wd * t)))
    if zeta == 1:
        return z_inf * (1 - np.exp(-omega_n * t) * (1 + omega_n * t))
    s1 = -omega_n * (zeta - math.sqrt(zeta ** 2 - 1))
    s2 = -omega_n * (zeta + math.sqrt(zeta ** 2 - 1))
    return z_inf * (1 + (s2 * np.exp(s1 * t) - s1 * np.exp(s2 * t)) / (s1 - s2))


@pytest.mark.parametrize('omega_n,zeta', [(300, 0.85), (240, 0.85), (300, 0.7), (240, 0.7),
                                          (50, 0.2), (80, 1.0), (60, 2.0)])
def test_step_response_at_1khz_matches_the_analytic_response(omega_n, zeta):
    f = ImpedanceFilter(M, omega_n, zeta, 1e-3)
    z = np.array([f.step(4.4) for _ in range(300)])
    t = np.arange(1, 301) * 1e-3
    expected = analytic_step(t, 4.4, omega_n, zeta)
    assert np.abs(z - expected).max() < 1e-9 * max(1.0, abs(expected).max() * 1e6)
    np.testing.assert_allclose(z, expected, rtol=1e-6, atol=1e-12)


@pytest.mark.parametrize('omega_n', [240, 300])
@pytest.mark.parametrize('zeta', [0.7, 0.85])
def test_bounded_and_convergent_at_20hz(omega_n, zeta):
    f = ImpedanceFilter(M, omega_n, zeta, 0.05)
    assert omega_n * 0.05 >= 12          # explicit Euler would diverge here
    z = np.array([f.step(4.4) for _ in range(40)])
    k = M * omega_n ** 2
    assert np.abs(z).max() <= 2 * 4.4 / k
    assert z[-1] == pytest.approx(-4.4 / k, rel=1e-9)
    assert np.all(np.abs(np.linalg.eigvals(f.ad)) < 1)


def test_explicit_euler_would_diverge_where_this_does_not():
    omega_n, zeta, dt = 300.0, 0.7, 0.05
    k, d = M * omega_n ** 2, 2 * zeta * omega_n * M
    a_c = np.array([[0, 1], [-k / M, -d / M]])
    assert np.abs(np.linalg.eigvals(np.eye(2) + dt * a_c)).max() > 1     # Euler: unstable
    f = ImpedanceFilter(M, omega_n, zeta, dt)
    assert np.abs(np.linalg.eigvals(f.ad)).max() < 1                      # this: stable
    # and it is the exact discretisation: Euler over 2^16 sub-steps converges to it
    n = 2 ** 16
    np.testing.assert_allclose(np.linalg.matrix_power(np.eye(2) + dt / n * a_c, n), f.ad,
                               rtol=1e-3, atol=1e-6)


def test_expm_against_known_values():
    np.testing.assert_allclose(expm(np.zeros((2, 2))), np.eye(2))
    r = expm(np.array([[0.0, -1.0], [1.0, 0.0]]) * 0.7)
    np.testing.assert_allclose(r, [[math.cos(0.7), -math.sin(0.7)],
                                   [math.sin(0.7), math.cos(0.7)]], atol=1e-14)
    np.testing.assert_allclose(expm(np.diag([3.0, -40.0])), np.diag(np.exp([3.0, -40.0])),
                               rtol=1e-12, atol=1e-20)


def test_eqs_7_8_and_bad_values():
    f = ImpedanceFilter(M, 300.0, 0.7, 0.05)
    assert math.sqrt(f.stiffness / M) == pytest.approx(300.0)
    assert f.damping / (2 * 300.0 * M) == pytest.approx(0.7)
    with pytest.raises(ValueError):
        f.step(float('nan'))
    for bad in (dict(omega_n=0.0), dict(omega_n=float('inf')), dict(zeta=-0.1)):
        kw = dict(mass=M, omega_n=300.0, zeta=0.7, dt=0.05)
        kw.update(bad)
        with pytest.raises(ValueError):
            ImpedanceFilter(**kw)


def test_the_virtual_mass_is_a_third_of_the_robot_mass():
    """M_virt of Sect. 4 (one third of the total mass, three feet in stance) is written once,
    in LegParams, as the paper prints it; it agrees with the robot model's mass."""
    from hexapod_description.robot import load_robot
    from hexapod_leg_controller.leg import LegParams
    third = load_robot().total_mass / 3
    assert abs(LegParams().virtual_mass - third) <= 5e-4 * third
