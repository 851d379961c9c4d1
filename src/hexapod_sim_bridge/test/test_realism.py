"""A less ideal robot (realism.py): sensor noise, bias, quantisation and a push; no ROS."""
import math

import numpy as np
import pytest

from hexapod_sim_bridge.realism import Realism, SensorModel
from hexapod_sim_bridge.sim_core import make_sim


def _snapshot():
    return make_sim('flat', 0.05).snapshot()


def test_the_ideal_robot_is_untouched():
    s = _snapshot()
    assert SensorModel(Realism(), 7).apply(s) is s


def test_noise_bias_and_quantisation_as_configured_and_seeded():
    r = Realism(force_noise_n=0.3, force_bias_n=0.2, gyro_noise=0.01, accel_noise=0.05,
                encoder_resolution=0.002)
    s = _snapshot()
    model = SensorModel(r, 42)
    draws = [model.apply(s) for _ in range(4000)]
    force = np.array([d.foot_force for d in draws]) - s.foot_force     # (n, 6, 3)
    # a bias per foot and axis, constant over the run; the noise about it
    np.testing.assert_allclose(force.mean(axis=0), model.force_bias, atol=0.03)
    assert force.std(axis=0).mean() == pytest.approx(0.3, rel=0.05)
    assert np.array([d.imu_gyro - s.imu_gyro for d in draws]).std() == pytest.approx(
        0.01, rel=0.05)
    assert np.array([d.imu_accel - s.imu_accel for d in draws]).std() == pytest.approx(
        0.05, rel=0.05)
    q = draws[0].position
    np.testing.assert_allclose(q / 0.002, np.round(q / 0.002), atol=1e-9)
    assert np.abs(q - s.position).max() <= 0.001 + 1e-12
    np.testing.assert_array_equal(draws[0].imu_quat, s.imu_quat)     # orientation exact
    # the same seed, the same run
    again = SensorModel(r, 42)
    np.testing.assert_array_equal(again.apply(s).foot_force, draws[0].foot_force)
    assert not np.array_equal(SensorModel(r, 43).apply(s).foot_force, draws[0].foot_force)


def test_a_push_moves_the_torso_its_way_during_its_window_only():
    r = Realism(push_time=0.2, push_force_n=40.0, push_duration=0.1, push_direction_deg=90.0)
    assert r.push_force(0.19) == (0.0, 0.0) and r.push_force(0.31) == (0.0, 0.0)
    fx, fy = r.push_force(0.25)
    assert abs(fx) < 1e-9 and fy == pytest.approx(40.0)
    pushed, still = make_sim('flat', 0.05, realism=r), make_sim('flat', 0.05)
    for _ in range(12):
        pushed.advance()
        still.advance()
    dy = pushed.snapshot().base_position[1] - still.snapshot().base_position[1]
    assert dy > 0.002, dy
    assert abs(still.snapshot().base_position[1]) < 1e-4


@pytest.mark.parametrize('bad,words', [
    (dict(force_noise_n=-0.1), 'force_noise_n'), (dict(gyro_noise=math.nan), 'gyro_noise'),
    (dict(push_force_n=1e6), 'push_force_n')])
def test_nonsense_is_refused_naming_it(bad, words):
    with pytest.raises(ValueError, match=words):
        Realism(**bad).validate()
