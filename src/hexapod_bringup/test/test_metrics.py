"""The report's measures (no ROS)."""
import math

from hexapod_bringup.metrics import (quat_to_rpy, run_metrics, stance_slippage,
                                     support_polygon_margin, tripod_alternation)
import numpy as np
import pytest


def _quat(roll, pitch, yaw):
    cr, sr = math.cos(roll / 2), math.sin(roll / 2)
    cp, sp = math.cos(pitch / 2), math.sin(pitch / 2)
    cy, sy = math.cos(yaw / 2), math.sin(yaw / 2)
    return [cr * cp * cy + sr * sp * sy, sr * cp * cy - cr * sp * sy,
            cr * sp * cy + sr * cp * sy, cr * cp * sy - sr * sp * cy]


def test_quat_to_rpy_round_trip():
    for rpy in [(0.1, -0.2, 0.3), (-0.5, 0.4, -2.0), (0.0, 0.0, 0.0)]:
        np.testing.assert_allclose(quat_to_rpy(np.array(_quat(*rpy))), rpy, atol=1e-12)


def test_support_margin():
    square = np.array([[1, 1, 0], [-1, 1, 0], [-1, -1, 0], [1, -1, 0]], float)
    assert support_polygon_margin(square, np.zeros(3)) == pytest.approx(1.0)
    assert support_polygon_margin(square, np.array([0.5, 0, 0])) == pytest.approx(0.5)
    assert support_polygon_margin(square, np.array([2.0, 0, 0])) == pytest.approx(-1.0)
    assert math.isnan(support_polygon_margin(square[:2], np.zeros(3)))


def test_slippage_counts_only_feet_in_contact():
    p = np.zeros((3, 6, 3))
    p[1, 0, 0], p[2, 0, 0] = 0.001, 0.003       # foot 0 slides 3 mm while in contact
    p[1, 1, 0], p[2, 1, 0] = 0.05, 0.10         # foot 1 swings
    c = np.ones((3, 6), bool)
    c[:, 1] = False
    np.testing.assert_allclose(stance_slippage(p, c)[:2], [0.003, 0.0])


def test_run_metrics_on_a_synthetic_run():
    t = np.arange(0, 10, 0.05)
    pos = np.stack([0.015 * t, 0 * t, 0.12 + 0.002 * np.sin(t)], 1)
    quat = np.array([_quat(0.02 * math.sin(x), 0.0, 0.0) for x in t])
    m = run_metrics(t, pos, quat, settle=0.0)
    assert m.distance == pytest.approx(0.015 * t[-1])
    assert m.roll_p2p_deg == pytest.approx(2 * math.degrees(0.02), rel=0.01)
    assert m.height_p2p_mm == pytest.approx(4.0, rel=0.01)
    assert not m.fell


def test_tripod_alternation():
    tri = (('a',), ('b',))
    contact = {'a': [False, True], 'b': [True, True]}
    mid = {'a': [True, True], 'b': [False, False]}
    assert tripod_alternation(contact, mid, tri) == pytest.approx(0.5)
