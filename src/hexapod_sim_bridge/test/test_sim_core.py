"""SimCore without ROS: interpolation, divergence guard, sign conventions."""
from hexapod_description.robot import JOINT_NAMES, load_robot
from hexapod_sim_bridge.sim_core import make_sim
import numpy as np
import pytest


def test_standing_snapshot_conventions():
    sim = make_sim('flat', 0.05)
    for _ in range(20):
        sim.advance()
    s = sim.snapshot()
    assert s.time == pytest.approx(1.0)
    assert s.foot_force[:, 2].sum() == pytest.approx(load_robot().total_mass * 9.81, rel=0.02)
    assert (s.foot_force[:, 2] > 0).all() and s.foot_contact.all()
    np.testing.assert_allclose(s.foot_contact_force.sum(), s.foot_force[:, 2].sum(), rtol=0.02)
    assert s.imu_accel[2] == pytest.approx(9.81, rel=0.02)
    assert s.base_quat[0] == pytest.approx(1.0, abs=1e-3)


def test_linear_interpolation_ramps_the_servo_targets():
    hold, lin = make_sim('flat', 0.05, 'hold'), make_sim('flat', 0.05, 'linear')
    i = JOINT_NAMES.index('lf_ctr')
    for sim in (hold, lin):
        sim.set_targets({'lf_ctr': 0.5})
        sim.advance()
    assert hold.data.ctrl[i] == pytest.approx(0.5) and lin.data.ctrl[i] == pytest.approx(0.5)
    # the ramped servo lags the held one after one tick
    assert lin.snapshot().position[i] < hold.snapshot().position[i]


@pytest.mark.parametrize('period,dt', [(0.0333, 0.001), (0.05, 0.03), (0.0, 0.001)])
def test_period_must_be_a_multiple_of_dt(period, dt):
    with pytest.raises(ValueError, match='multiple'):
        make_sim('flat', period, timestep=dt)


def test_diverged_physics_is_reset_not_propagated(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)     # MuJoCo writes its warning to ./MUJOCO_LOG.TXT
    sim = make_sim('flat', 0.05)
    sim.data.qvel[:] = 1e30   # a state no physics survives
    ok = sim.advance()
    assert not ok and sim.physics_resets == 1
    assert np.isfinite(sim.snapshot().position).all()


def test_bad_interpolation_and_scene_file():
    with pytest.raises(ValueError, match='interpolation'):
        make_sim('flat', 0.05, 'cubic')
    with pytest.raises(FileNotFoundError):
        make_sim('/nonexistent.xml', 0.05)
