"""The simulated IMU's per-tick gyro and accelerometer (realism imu_filter), without ROS: a
point sample at the tick or the mean of the control period's physics steps."""
import math

from hexapod_description.parameters import check_values
from hexapod_description.robot import JOINT_NAMES
from hexapod_sim_bridge.parameters import REALISM_PARAMETERS
from hexapod_sim_bridge.realism import Realism
from hexapod_sim_bridge.sim_core import make_sim
import numpy as np
import pytest

PERIOD = 0.05
COXAE = [j for j in JOINT_NAMES if j.endswith('_tc')]


def _yaw(q: np.ndarray) -> float:
    w, x, y, z = q
    return math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))


def _twist(imu_filter: str, ticks: int = 40, **realism):
    """The torso turned in place on its planted feet: every coxa's target stepped 0.02 rad a
    tick for 20 ticks (held within each tick, so the servos chase a step each period and the
    torso's yaw rate peaks and dies within it), then held. Per tick: the snapshot."""
    sim = make_sim('flat', PERIOD, realism=Realism(imu_filter=imu_filter, **realism))
    for _ in range(10):                      # settled on its feet
        sim.advance()
    start = sim.snapshot().position[[JOINT_NAMES.index(j) for j in COXAE]]
    shots = [sim.snapshot()]
    for k in range(ticks):
        a = 0.02 * min(k + 1, 20)
        sim.set_targets({j: float(s + a) for j, s in zip(COXAE, start)})
        sim.advance()
        shots.append(sim.snapshot())
    return sim, shots


def test_a_turn_in_place_integrates_to_its_yaw_with_the_mean_and_not_with_a_sample():
    for imu_filter, close in (('mean', True), ('sample', False)):
        _, shots = _twist(imu_filter)
        truth = _yaw(shots[-1].base_quat) - _yaw(shots[0].base_quat)
        gyro = PERIOD * sum(s.imu_gyro[2] for s in shots[1:])     # sum w_k T
        assert abs(truth) > 0.2                                    # it did turn (rad)
        assert (abs(gyro - truth) <= 0.01 * abs(truth)) == close, (imu_filter, gyro, truth)


def test_the_filter_changes_the_imu_readings_only():
    (sim_s, sample), (_, mean) = _twist('sample', 25), _twist('mean', 25)
    for a, b in zip(sample, mean):
        for name in ('position', 'velocity', 'effort', 'foot_force', 'base_quat', 'imu_quat'):
            np.testing.assert_array_equal(getattr(a, name), getattr(b, name))
    assert not np.array_equal(sample[5].imu_gyro, mean[5].imu_gyro)
    # sample: the sensor of the physics step before the tick, as it has always been
    sd, (g0, g1), (a0, a1) = sim_s.data.sensordata, sim_s._sensor['imu_gyro'], \
        sim_s._sensor['imu_accel']
    np.testing.assert_array_equal(sample[-1].imu_gyro, sd[g0:g1])
    np.testing.assert_array_equal(sample[-1].imu_accel, sd[a0:a1])
    # the mean's specific force: g up when the turn is over (the period's servo shake gone)
    assert mean[-1].imu_accel[2] == pytest.approx(9.81, rel=0.01)


def test_a_sensor_latency_of_one_period_delays_the_mean_by_one_tick():
    _, now = _twist('mean', 12)
    _, late = _twist('mean', 12, sensor_latency_ms=1e3 * PERIOD)
    for k in range(2, len(now)):
        np.testing.assert_allclose(late[k].imu_gyro, now[k - 1].imu_gyro, rtol=0, atol=1e-12)
        np.testing.assert_allclose(late[k].imu_accel, now[k - 1].imu_accel, rtol=0,
                                   atol=1e-12)


def test_an_unknown_filter_is_refused_naming_the_key():
    with pytest.raises(ValueError, match='imu_filter must be one of sample, mean'):
        Realism(imu_filter='boxcar').validate()
    with pytest.raises(ValueError, match='imu_filter'):          # the experiment's table
        check_values(REALISM_PARAMETERS, {'imu_filter': 'boxcar'})
    assert check_values(REALISM_PARAMETERS, {'imu_filter': 'mean'}) == {'imu_filter': 'mean'}
    assert Realism().imu_filter == 'sample'                      # Table 1's, the default
