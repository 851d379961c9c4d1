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


def test_foot_loads_report_the_first_crossing_within_the_period_and_the_peak():
    from hexapod_sim_bridge.sim_core import make_sim
    sim = make_sim('flat', 0.05)
    sim.force_threshold = 1.0
    sim.advance()                 # placed at the keyframe: the load builds in this period
    assert np.isfinite(sim.crossing_time).all()
    for _ in range(5):
        sim.advance()             # standing: every foot loaded all period, nothing rises
    assert (sim.peak_load > 2.0).all() and np.isnan(sim.crossing_time).all()
    # lift the lf foot for a period, then put it down: the load rises within the next one
    sim._last_load[:] = 0.0       # as if the feet had been unloaded at the period's start
    t0 = sim.time
    sim.advance()
    assert np.isfinite(sim.crossing_time).all()
    assert (t0 <= sim.crossing_time).all() and (sim.crossing_time < sim.time).all()
    # the standing feet carry the robot's weight between them (a peak over the period is a
    # little above the mean load)
    weight = sim.model.body_subtreemass[1] * -sim.model.opt.gravity[2]
    assert weight == pytest.approx(1.347 * 9.81, rel=0.01)
    assert sim.peak_load.sum() == pytest.approx(weight, rel=0.1), sim.peak_load


def test_crossing_is_taken_from_below_to_above_only():
    from hexapod_sim_bridge.sim_core import make_sim
    sim = make_sim('flat', 0.01)
    load = np.array([1.5, 0.5, 2.0, 3.0, 0.5, 1.2, 0.0, 0.0, 0.0, 0.0])
    sim._loads[:] = -load[:, None]        # the sensor reads the negated load
    sim._load_time[:] = np.arange(10) * 0.001
    sim._last_load[:] = 0.0               # unloaded before: the first step is the rise
    sim._foot_loads()
    np.testing.assert_allclose(sim.crossing_time, 0.0)
    np.testing.assert_allclose(sim.peak_load, 3.0)
    sim._last_load[:] = 5.0               # loaded before: the first rise is at step 2
    sim._foot_loads()
    np.testing.assert_allclose(sim.crossing_time, 0.002)
    sim._loads[:] = -0.5                  # never above: no crossing
    sim._foot_loads()
    assert np.isnan(sim.crossing_time).all()


def test_joint_work_by_hand():
    from hexapod_sim_bridge.sim_core import joint_work
    # two steps of 1 ms, three joints: powers in W
    power = np.array([[2.0, -1.0, 0.5], [1.0, 3.0, -4.0]])
    positive, absolute = joint_work(power, 0.001)
    assert positive == pytest.approx((2.0 + 0.5 + 1.0 + 3.0) * 0.001)
    assert absolute == pytest.approx((2.0 + 1.0 + 0.5 + 1.0 + 3.0 + 4.0) * 0.001)


def test_the_servos_do_work_when_the_robot_moves_and_none_when_it_is_still():
    from hexapod_sim_bridge.sim_core import make_sim
    sim = make_sim('flat', 0.05)
    for _ in range(20):                 # settled standing: nearly nothing moves
        sim.advance()
    still = sim.absolute_work
    lift = {'lf_ctr': sim.targets[JOINT_NAMES.index('lf_ctr')] + 0.3}  # against gravity
    sim.set_targets(lift)
    sim.advance()
    assert sim.positive_work > 10 * max(still, 1e-6) and sim.positive_work > 1e-3
    assert sim.absolute_work >= sim.positive_work
