"""A bag written without a ROS graph (rosbags' types), for the tests of what reads bags."""
from pathlib import Path

from hexapod_recording.bag import BagWriter, typestore
from hexapod_description.mjcf import build_urdf, standing_joint_angles
from hexapod_description.robot import JOINT_NAMES, LEGS, load_robot
from hexapod_description.robot_state import RobotStateModel, Transform
import numpy as np
import yaml


def write_bag(path: Path, name: str = 'synthetic', duration: float = 1.0, rate: float = 20.0,
              lift: float = 0.0) -> Path:
    """A bag of a robot standing on the paper's blocks and drifting forward, its left front
    foot in contact on odd ticks and early on every fourth (messages from rosbags' types)."""
    robot = load_robot()
    stand = standing_joint_angles(robot)
    joints = np.array([float(q) for leg in LEGS for q in stand[leg]])
    config = yaml.safe_dump(dict(name=name, scene='paper_blocks', duration=duration))
    ts = typestore()
    T = ts.types
    w = BagWriter(path, flush_period=0.0, custom_data={'config': config}, ts=ts)
    model = RobotStateModel(build_urdf(robot))
    types = {'/joint_states': 'sensor_msgs/msg/JointState', '/tf': 'tf2_msgs/msg/TFMessage',
             '/body/pose': 'geometry_msgs/msg/PoseStamped',
             **{f'/feet/{leg}/wrench': 'geometry_msgs/msg/WrenchStamped' for leg in LEGS},
             **{f'/legs/{leg}/state': 'hexapod_msgs/msg/LegState' for leg in LEGS}}
    for topic, msgtype in types.items():
        w.add_topic(topic, msgtype, [{}])
    w.add_topic('/robot_description', 'std_msgs/msg/String', [{'durability': 'transient_local'}])
    w.write('/robot_description', 0, bytes(ts.serialize_cdr(T['std_msgs/msg/String'](
        build_urdf(robot)), 'std_msgs/msg/String')))
    V, P = T['geometry_msgs/msg/Vector3'], T['geometry_msgs/msg/Point']
    empty = np.array([], dtype=float)
    for k in range(int(round(duration * rate)) + 1):
        ns = int(round(k * 1e9 / rate))
        header = T['std_msgs/msg/Header'](T['builtin_interfaces/msg/Time'](
            ns // 10**9, ns % 10**9), '')
        msgs = {
            '/joint_states': T[types['/joint_states']](
                header, list(JOINT_NAMES), joints, empty, empty),
            '/body/pose': T[types['/body/pose']](header, T['geometry_msgs/msg/Pose'](
                P(0.05 * k / rate, 0.0, robot.standing_body_height + lift),
                T['geometry_msgs/msg/Quaternion'](0.0, 0.0, 0.0, 1.0)))}
        for leg in LEGS:
            msgs[f'/feet/{leg}/wrench'] = T['geometry_msgs/msg/WrenchStamped'](
                header, T['geometry_msgs/msg/Wrench'](V(0.0, 0.0, 4.0), V(0.0, 0.0, 0.0)))
            lf = leg == 'lf'
            msgs[f'/legs/{leg}/state'] = T['hexapod_msgs/msg/LegState'](
                header=header, leg=leg, planned_phase=1, phase=1,
                contact=not lf or k % 2 == 1, normal_force=4.0,
                early_touchdown=lf and k % 4 == 1, touchdown_event=False,
                impedance_offset=0.0, reactive_offset=V(0.0, 0.0, 0.0),
                commanded_foot_position=P(0.0, 0.0, 0.0), joint_targets=np.zeros(3),
                ik_reachable=True, inputs_missing=False)
        base = Transform('world', 'base_link', np.array([msgs['/body/pose'].pose.position.x, 0.0,
                                                         robot.standing_body_height + lift]),
                         np.array([1.0, 0.0, 0.0, 0.0]))
        msgs['/tf'] = T['tf2_msgs/msg/TFMessage']([T['geometry_msgs/msg/TransformStamped'](
            header=T['std_msgs/msg/Header'](header.stamp, t.parent), child_frame_id=t.child,
            transform=T['geometry_msgs/msg/Transform'](V(*t.translation), T[
                'geometry_msgs/msg/Quaternion'](*t.rotation[1:], t.rotation[0])))
            for t in [base] + model.transforms(dict(zip(JOINT_NAMES, joints)))])
        for topic, msg in msgs.items():
            w.write(topic, ns, bytes(ts.serialize_cdr(msg, types[topic])))
    w.close()
    return path
