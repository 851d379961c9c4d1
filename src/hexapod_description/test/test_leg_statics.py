"""The leg's statics (leg_statics.py) against the forward kinematics and against MuJoCo's own
model of the same robot: the Jacobian, gravity, the mass matrix, and the foot force a standing
robot's servo torques imply against its load cells."""
import math

from hexapod_description.kinematics import hexapod_kinematics
from hexapod_description.leg_statics import foot_jacobian, foot_force, FootForceEstimator
from hexapod_description.leg_statics import gravity_in_base, gravity_torques, mass_matrix
from hexapod_description.mjcf import build_mjcf
from hexapod_description.robot import JOINT_NAMES, leg_joint_names, LEGS, load_robot
import mujoco
import numpy as np
import pytest

ROBOT = load_robot()
KIN = hexapod_kinematics(ROBOT)


def _angles(rng, leg):
    k = KIN[leg]
    return rng.uniform(k.lower + 0.05, k.upper - 0.05)


def test_the_jacobian_is_the_derivative_of_the_forward_kinematics():
    rng = np.random.default_rng(3)
    h = 1e-6
    for leg in LEGS:
        for _ in range(50):
            q = _angles(rng, leg)
            numeric = np.stack([(KIN[leg].fk(q + h * e) - KIN[leg].fk(q - h * e)) / (2 * h)
                                for e in np.eye(3)], axis=1)
            assert np.allclose(foot_jacobian(KIN[leg], q), numeric, atol=1e-7)


def _model_at(qpos_legs, quat=(1.0, 0.0, 0.0, 0.0)):
    m = mujoco.MjModel.from_xml_string(build_mjcf(ROBOT, 'flat'))
    m.opt.gravity[:] = (0.0, 0.0, ROBOT.sim.get('gravity', -9.81))
    d = mujoco.MjData(m)
    d.qpos[3:7] = quat
    dof = {}
    for name, value in qpos_legs.items():
        j = m.joint(name)
        d.qpos[m.jnt_qposadr[j.id]] = value
        dof[name] = m.jnt_dofadr[j.id]
    mujoco.mj_forward(m, d)
    return m, d, dof


def test_gravity_and_mass_matrix_are_mujocos():
    """At rest MuJoCo's bias force is gravity's negative; its joint-space inertia, less the
    servos' armature and the torso's coupling, is the leg's M(q): the same rods."""
    rng = np.random.default_rng(5)
    quat = np.array([0.96, 0.1, -0.2, 0.15])
    quat /= np.linalg.norm(quat)
    angles = {leg: _angles(rng, leg) for leg in LEGS}
    named = {n: a for leg in LEGS for n, a in zip(leg_joint_names(leg), angles[leg])}
    m, d, dof = _model_at(named, quat)
    full = np.zeros((m.nv, m.nv))
    mujoco.mj_fullM(m, d, full)
    g = gravity_in_base(quat, ROBOT.sim.get('gravity', -9.81))
    for leg in LEGS:
        idx = [dof[n] for n in leg_joint_names(leg)]
        assert np.allclose(gravity_torques(ROBOT, KIN[leg], angles[leg], g),
                           -d.qfrc_bias[idx], atol=1e-9)
        mine = mass_matrix(ROBOT, KIN[leg], angles[leg]) + ROBOT.servo.armature * np.eye(3)
        assert np.allclose(mine, full[np.ix_(idx, idx)], rtol=1e-6, atol=1e-9)


def test_a_standing_robots_servo_torques_are_its_load_cells():
    """The robot standing still on flat ground (held 1 s): each foot's estimate from its three
    servo torques within 2 % of the load cell's normal load, and the six within 1 % of the
    robot's weight."""
    m = mujoco.MjModel.from_xml_string(build_mjcf(ROBOT, 'flat'))
    d = mujoco.MjData(m)
    mujoco.mj_resetDataKeyframe(m, d, 0)
    d.ctrl[:] = [d.qpos[m.jnt_qposadr[m.joint(n).id]] for n in JOINT_NAMES]
    for _ in range(1000):
        mujoco.mj_step(m, d)
    q = np.array([d.qpos[m.jnt_qposadr[m.joint(n).id]] for n in JOINT_NAMES])
    dq = np.array([d.qvel[m.jnt_dofadr[m.joint(n).id]] for n in JOINT_NAMES])
    tau = np.array([d.actuator_force[m.actuator(f'{n}_servo').id] for n in JOINT_NAMES])
    quat = d.qpos[3:7].copy()
    est = FootForceEstimator(ROBOT, ROBOT.servo).update(1.0, q, dq, tau, quat)
    cells = np.array([-d.sensordata[m.sensor(f'{leg}_foot_force').adr[0] + 2]
                      for leg in LEGS])
    assert np.allclose(est[:, 2], cells, rtol=0.02), (est[:, 2], cells)
    weight = ROBOT.total_mass * 9.81
    world_z = sum((KIN[leg].foot_rotation(q[3 * i:3 * i + 3]) @ est[i])[2]
                  for i, leg in enumerate(LEGS))
    assert math.isclose(world_z, weight, rel_tol=0.01), (world_z, weight)


def test_the_damped_solution_is_bounded_where_the_leg_is_stretched():
    q = np.array([0.0, 0.0, 0.0])            # femur and tibia in line: J loses a rank
    f = foot_force(KIN['lf'], q, np.array([0.0, 0.1, 0.1]))
    assert np.all(np.isfinite(f)) and np.linalg.norm(f) < 1e3


def test_bad_inputs_are_refused():
    est = FootForceEstimator(ROBOT, ROBOT.servo)
    z = np.zeros(18)
    with pytest.raises(ValueError, match='finite'):
        est.update(0.0, np.full(18, np.nan), z, z)
    with pytest.raises(ValueError):
        est.update(0.0, np.zeros(17), z, z)
    with pytest.raises(ValueError, match='unit quaternion'):
        est.update(0.0, z, z, z, (0.0, 0.0, 0.0, 0.0))


def test_the_period_mean_form_recovers_a_known_force_on_a_moving_leg():
    """S3 on a synthetic leg: joints on a sinusoid, the torque of each of 50 sub-steps from
    S1 with a known foot force, reported as the period's mean; the estimate is that force to
    0.5 N (the links' inertia and gravity held at the tick's angles) for the XM430's large
    rotor and the ideal servo's small one. The first tick (no last speeds) and a repeated
    stamp (dt 0) use the speeds as they are."""
    from hexapod_description.leg_statics import FRICTION_SPEED
    kin, leg = KIN['lf'], 'lf'
    home = kin.ik(ROBOT.standing_foot(leg)).angles
    force = np.array([0.5, -0.3, 3.0])                      # the ground's, base_link
    g = gravity_in_base((1.0, 0.0, 0.0, 0.0), -9.81)
    for servo in (ROBOT.servo_model('xm430_w350'), ROBOT.servo):
        est = FootForceEstimator(ROBOT, servo, legs=(leg,))

        def state(t):
            w = 2 * np.pi * 1.0
            return home + 0.2 * np.sin(w * t + np.arange(3)), 0.2 * w * np.cos(
                w * t + np.arange(3)), -0.2 * w * w * np.sin(w * t + np.arange(3))

        def torque(t):                                      # S1 solved for tau
            q, dq, ddq = state(t)
            inertia = mass_matrix(ROBOT, kin, q) + servo.armature * np.eye(3)
            return (inertia @ ddq + servo.damping * dq +
                    servo.frictionloss * np.tanh(dq / FRICTION_SPEED) -
                    gravity_torques(ROBOT, kin, q, g) - foot_jacobian(kin, q).T @ force)

        errors = []
        for k in range(1, 40):
            t = 0.05 * k
            tau = np.mean([torque(t - 0.05 + 0.05 * (i + 1) / 50) for i in range(50)], axis=0)
            q, dq, _ = state(t)
            got = est.update(t, q, dq, tau)[0]
            if k > 1:
                errors.append(np.linalg.norm(KIN[leg].foot_rotation(q) @ got - force))
        assert max(errors) < 0.5, (servo, max(errors))
        again = est.update(t, q, dq, tau)                   # the same stamp: dt 0
        assert np.all(np.isfinite(again))
