"""A simulated robot without load cells (realism foot_force estimated, no ROS): the feet's
forces from the servos' reported torques (hexapod_description.leg_statics) in place of the
load cells', the torques reported at the servo model's resolution and, with effort_filter
mean, as the period's mean."""
from hexapod_description.kinematics import hexapod_kinematics
from hexapod_description.leg_statics import foot_force
from hexapod_description.robot import JOINT_NAMES, LEGS, load_robot
from hexapod_sim_bridge.core import BridgeCore
import numpy as np
import pytest


def _core(**realism):
    return BridgeCore(dict(scene='flat', duration=5.0, **realism))


def _hold(core, ticks):
    for _ in range(ticks):
        q = core.sim.snapshot().position
        core.command(JOINT_NAMES, q.tolist(), stamp_ns=core.stamp_ns)
        core.advance()


@pytest.mark.parametrize('servo', ['ideal', 'xm430_w350', 'ax12a'])
def test_a_standing_robots_estimate_is_its_load_cells(servo):
    core = _core(servo=servo, foot_force='estimated', effort_filter='mean')
    _hold(core, 20)                             # 1 s standing still
    truth = core.sim.snapshot()
    seen = core.sense()
    # standing still, the gears' dry friction (frictionloss f_c) holds part of the load
    # without the servo's torque: the estimate is the load cell's within what f_c at each of
    # the leg's joints is at the foot (sum_i |(R^T J^-T)_zi| f_c)
    robot = load_robot()
    f_c = robot.servo_model(servo).frictionloss
    kin = hexapod_kinematics(robot)
    band = [sum(abs((kin[leg].foot_rotation(q).T @ foot_force(kin[leg], q, f_c * e))[2])
                for e in np.eye(3)) for leg, q in zip(LEGS, seen.position.reshape(6, 3))]
    error = np.abs(seen.foot_force[:, 2] - truth.foot_force[:, 2])
    assert np.all(error <= np.array(band) + 0.02 * truth.foot_force[:, 2]), (error, band)
    assert not seen.foot_torque.any()           # three joints give a force, no moment
    step = load_robot().servo_model(servo).effort_resolution
    if step:
        units = seen.effort / step
        assert np.allclose(units, np.round(units), atol=1e-6)
    else:
        assert np.array_equal(seen.effort, truth.effort)


def test_the_mean_effort_is_the_periods_and_the_sample_its_last_step():
    core, mean = _core(servo='xm430_w350'), _core(servo='xm430_w350', effort_filter='mean')
    sums = np.zeros(len(JOINT_NAMES))
    for c in (core, mean):
        q = c.sim.snapshot().position + 0.05      # a step of every target: the servos move
        c.command(JOINT_NAMES, q.tolist(), stamp_ns=c.stamp_ns)
    steps = mean.sim.substeps
    original = mean.sim.data

    def record():
        sums[:] += original.actuator_force[mean.sim._act]
    import mujoco
    step = mujoco.mj_step

    def counting(m, d):
        step(m, d)
        if d is original:
            record()
    mujoco.mj_step = counting
    try:
        core.advance()
        mean.advance()
    finally:
        mujoco.mj_step = step
    resolution = load_robot().servo_model('xm430_w350').effort_resolution
    assert np.allclose(mean.sense().effort, sums / steps, atol=resolution / 2 + 1e-12)
    assert not np.allclose(core.sense().effort, mean.sense().effort, atol=0.05)


def test_a_load_cell_robot_is_untouched_and_names_are_checked():
    a, b = _core(), _core(foot_force='load_cell', effort_filter='sample')
    assert np.array_equal(a.sense().foot_force, b.sense().foot_force)
    with pytest.raises(ValueError, match='foot_force must be one of load_cell, estimated'):
        _core(foot_force='guessed')
    with pytest.raises(ValueError, match='effort_filter'):
        _core(effort_filter='boxcar')


def test_a_load_cells_noise_with_no_load_cell_is_refused():
    with pytest.raises(ValueError, match='force_noise_n, force_bias_n: a load cell'):
        _core(foot_force='estimated', force_noise_n=0.3)
