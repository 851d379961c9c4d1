"""The URDF and robot_state's transforms against MuJoCo's kinematics of the MJCF."""
import math

import mujoco
import numpy as np
import pytest

from hexapod_description.mjcf import build_mjcf, build_urdf
from hexapod_description.robot import JOINT_NAMES, LEGS
from hexapod_description.robot_state import RobotStateModel, rpy_quat, Transform, urdf_joints


def _random_state(m, d, rng):
    d.qpos[:3] = rng.normal(size=3)
    q = rng.normal(size=4)
    d.qpos[3:7] = q / np.linalg.norm(q)
    positions = {}
    for name in JOINT_NAMES:
        j = m.joint(name)
        positions[name] = d.qpos[j.qposadr[0]] = rng.uniform(*j.range)
    mujoco.mj_kinematics(m, d)
    return positions


def _same_rotation(a, b):
    return min(np.abs(a - b).max(), np.abs(a + b).max())    # q and -q are one rotation


def test_tf_of_any_joint_configuration_is_mujocos_body_poses():
    m = mujoco.MjModel.from_xml_string(build_mjcf(scene='flat'))
    d = mujoco.MjData(m)
    model = RobotStateModel(build_urdf())
    rng = np.random.default_rng(7)
    for _ in range(50):
        positions = _random_state(m, d, rng)
        base = Transform('world', 'base_link', d.qpos[:3].copy(), d.qpos[3:7].copy())
        poses = model.link_poses(positions, base)
        assert len(poses) == 1 + 4 * len(LEGS)      # base, coxa, femur, tibia, foot
        for link, pose in poses.items():
            body = m.body(link).id
            assert np.abs(pose.translation - d.xpos[body]).max() < 1e-6, link
            assert _same_rotation(pose.rotation, d.xquat[body]) < 1e-6, link


def test_urdf_has_the_18_revolute_joints_of_joint_states_and_mujoco_reads_it():
    joints = urdf_joints(build_urdf())
    revolute = [j.name for j in joints if j.type == 'revolute']
    assert revolute == list(JOINT_NAMES)
    assert sorted(j.child for j in joints if j.type == 'fixed') == sorted(
        f'{leg}_foot' for leg in LEGS)
    # a second, independent URDF parser: MuJoCo's
    m = mujoco.MjModel.from_xml_string(build_urdf())
    hinge = mujoco.mjtJoint.mjJNT_HINGE
    hinges = [m.joint(i).name for i in range(m.njnt) if m.jnt_type[i] == hinge]
    assert hinges == list(JOINT_NAMES)
    # and its kinematics of the URDF are ours (its fixed base is base_link at the origin)
    d = mujoco.MjData(m)
    model = RobotStateModel(build_urdf())
    rng = np.random.default_rng(3)
    for _ in range(10):
        positions = {n: rng.uniform(-1, 1) for n in JOINT_NAMES}
        for n, q in positions.items():
            d.qpos[m.joint(n).qposadr[0]] = q
        mujoco.mj_kinematics(m, d)
        poses = model.link_poses(positions)
        for i in range(1, m.nbody):
            name = m.body(i).name
            assert np.abs(poses[name].translation - d.xpos[i]).max() < 1e-6, name


def test_urdf_has_materials_and_geometry():
    urdf = build_urdf()
    for colour in ('torso', 'leg', 'foot'):
        assert f'<material name="{colour}">' in urdf
    assert urdf.count('<visual>') == 1 + 4 * len(LEGS)


def test_rpy_is_fixed_axis_roll_pitch_yaw():
    # yaw of 90 deg after a roll of 90 deg: x -> y, and z (rolled to -y) -> x
    q = rpy_quat(math.pi / 2, 0, math.pi / 2)
    t = Transform('a', 'b', np.zeros(3), q)
    probe = Transform('b', 'c', np.array([0.0, 0.0, 1.0]), np.array([1.0, 0, 0, 0]))
    assert np.allclose(t.then(probe).translation, [1.0, 0.0, 0.0])


@pytest.mark.parametrize('urdf,words', [
    ('<robot', 'not XML'),
    ('<robot><link name="a"/><joint name="j" type="prismatic"><parent link="a"/>'
     '<child link="a"/></joint></robot>', "type 'prismatic'"),
    ('<robot><link name="a"/><joint name="j" type="fixed"><parent link="a"/>'
     '<child link="b"/></joint></robot>', "child link 'b'"),
    ('<robot><link name="a"/><link name="b"/><joint name="j" type="fixed"><parent link="a"/>'
     '<child link="b"/><origin xyz="0 nan 0"/></joint></robot>', 'three finite numbers'),
    ('<robot><link name="a"/><link name="b"/><joint name="j" type="revolute"><parent link="a"/>'
     '<child link="b"/><axis xyz="0 0 0"/></joint></robot>', 'zero axis'),
])
def test_a_bad_urdf_is_refused_naming_what(urdf, words):
    with pytest.raises(ValueError, match=words):
        urdf_joints(urdf)


def test_non_finite_joint_positions_are_skipped_not_published():
    model = RobotStateModel(build_urdf())
    out = model.transforms({'lf_tc': float('nan'), 'lf_ctr': 0.3, 'unknown': 1.0})
    assert [t.child for t in out] == ['lf_femur']
