"""A robot without load cells (servo config capabilities foot_force: estimated, the PhantomX):
the driver's feet from the joints it decodes (driver_node.EstimatedFeet over
ServoConfig.joint), no ROS. A standing leg's servo torques are tau = -(tau_g + J^T F)
(leg_statics eq. S1 at rest); through the AX-12A's registers (position 0.29 deg, load 1.5
mN m a unit) and back, the estimate is F again."""
from hexapod_description.leg_statics import FootForceEstimator, foot_jacobian
from hexapod_description.leg_statics import gravity_in_base, gravity_torques, UPRIGHT
from hexapod_description.mjcf import standing_joint_angles
from hexapod_description.robot import JOINT_NAMES, LEGS, load_robot
from hexapod_dynamixel.capabilities import parse_capabilities
from hexapod_dynamixel.driver_node import EstimatedFeet
from hexapod_dynamixel.units import load_servo_config, servo_config_path
import numpy as np
import pytest
import yaml

ROBOT = load_robot('phantomx')
TILT = (np.cos(0.1), np.sin(0.1), 0.0, 0.0)      # 0.2 rad of roll, w x y z


def _config(reversed_joints=()):
    """The packaged PhantomX config, some servos mounted the other way (direction -1)."""
    data = yaml.safe_load(servo_config_path('phantomx').read_text())
    for j in reversed_joints:
        data['joints'][j]['direction'] = -1
    return load_servo_config(data)


def _stance(force_foot, quat=UPRIGHT):
    """(q, tau) (18,) of legs standing still at the standing posture, each foot loaded with
    force_foot (6, 3, {leg}_foot): tau = -(tau_g + J^T R_foot F_foot)."""
    kin = FootForceEstimator(ROBOT, ROBOT.servo).kin
    g = gravity_in_base(quat, ROBOT.sim.get('gravity', -9.81))
    angles = standing_joint_angles(ROBOT)
    q, tau = [], []
    for leg, f in zip(LEGS, force_foot):
        a = angles[leg]
        f_base = kin[leg].foot_rotation(a) @ f
        tau.extend(-(gravity_torques(ROBOT, kin[leg], a, g) + foot_jacobian(kin[leg], a).T
                     @ f_base))
        q.extend(a)
    return np.array(q), np.array(tau)


def _read(config, q, dq, tau):
    """The 18 joints as the driver decodes them from the present blocks the servos answer
    (the emulator's encoding: ticks, speed and load units)."""
    out = []
    for j, a, w, t in zip(JOINT_NAMES, q, dq, tau):
        s = config.servos[j]
        data = s.model.encode(s.to_ticks(a), s.to_velocity_units(w), config.effort_units(s, t))
        out.append(config.joint(s, data))
    return (np.array(v) for v in zip(*out))


def _loads():
    weight = -ROBOT.sim.get('gravity', -9.81) * ROBOT.total_mass
    rng = np.random.default_rng(3)
    f = np.zeros((len(LEGS), 3))
    f[:, 2] = weight / len(LEGS) * rng.uniform(0.5, 1.5, len(LEGS))
    f[:, :2] = rng.uniform(-0.5, 0.5, (len(LEGS), 2))     # some friction along the ground
    return f


@pytest.mark.parametrize('reversed_joints', [(), ('lf_ctr', 'rm_fti', 'rr_tc')])
def test_a_standing_robots_feet_come_back_through_the_servos(reversed_joints):
    config = _config(reversed_joints)
    force = _loads()
    q, tau = _stance(force)
    q_read, dq_read, tau_read = _read(config, q, np.zeros(18), tau)
    feet = EstimatedFeet(ROBOT)
    got = feet.forces(0.0, q_read, dq_read, tau_read)
    # the registers' steps: 0.0051 rad of angle (J, tau_g), 1.5 mN m of load
    assert np.allclose(got, force, atol=0.05), got - force
    assert not np.allclose(got, _loads() * [1, 1, 0.5], atol=0.1)
    assert got.shape == (len(LEGS), 3) and not feet.torque.any()
    # exactly the estimator's numbers on the same joints, tick after tick (its q'', q')
    ref = FootForceEstimator(ROBOT, ROBOT.servo)
    ref.update(0.0, q_read, dq_read, tau_read)
    moved = q_read + 0.01
    assert np.array_equal(feet.forces(0.05, moved, dq_read + 0.2, tau_read),
                          ref.update(0.05, moved, dq_read + 0.2, tau_read))


def test_the_boards_orientation_tilts_gravity_and_a_bad_one_is_ignored():
    force = _loads()
    q, tau = _stance(force, TILT)
    feet = EstimatedFeet(ROBOT)
    upright = feet.forces(0.0, q, np.zeros(18), tau)
    assert not np.allclose(upright, force, atol=0.05)         # gravity taken upright
    assert feet.orient(TILT)
    # (the damped least squares' lambda leaves 5e-4 of the force)
    assert np.allclose(feet.forces(0.0, q, np.zeros(18), tau), force, atol=0.01)
    for bad in ((0.0, 0.0, 0.0, 0.0), (np.nan, 0.0, 0.0, 1.0), (1.0, 0.0, 0.0)):
        assert not feet.orient(bad)
    assert feet.imu_quat == pytest.approx(TILT)               # the last good one kept


def test_the_stock_phantomx_claims_no_foot_force_and_an_estimate_needs_effort():
    caps = load_servo_config('phantomx').capabilities
    assert (caps.foot_force, caps.effort, caps.imu) == ('none', 'measured', False)
    assert parse_capabilities(dict(foot_force='estimated', effort='measured')).foot_force == \
        'estimated'
    with pytest.raises(ValueError, match='estimated from the joint effort'):
        parse_capabilities(dict(foot_force='estimated', effort='none'))


def test_the_simulated_servos_report_their_torque_in_the_drivers_units():
    """robot.yaml's effort_resolution of each servo model is one unit of what its driver
    decodes: the XM430's present current (AMP_PER_UNIT x torque_per_amp), the AX-12A's present
    load (stall_torque / LOAD_FULL_SCALE)."""
    from hexapod_dynamixel.units import AMP_PER_UNIT
    from hexapod_dynamixel.models import LOAD_FULL_SCALE
    robot = load_robot()
    xm, ax = load_servo_config(''), load_servo_config('phantomx')
    assert robot.servo_model('xm430_w350').effort_resolution == pytest.approx(
        AMP_PER_UNIT * xm.torque_per_amp, rel=2e-3)
    assert robot.servo_model('ax12a').effort_resolution == pytest.approx(
        ax.stall_torque / LOAD_FULL_SCALE, rel=2e-3)
