"""What the project's nodes share on the ROS side: the QoS of the robot interface and
planner/leg topics, parameter declaration with ParameterDescriptor (description, range,
read_only), and the finiteness check of their set-parameters callbacks.

The rest of hexapod_description never imports ROS; this module does (rclpy.qos and
rcl_interfaces only).
"""
from __future__ import annotations

import math
from typing import Any, Callable, Iterable, Optional, Sequence, Tuple

from rcl_interfaces.msg import FloatingPointRange, ParameterDescriptor, SetParametersResult
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

# Sensor, command, target and state topics: reliable, keep last 10 (lockstep loses nothing).
INTERFACE_QOS = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE,
                           history=HistoryPolicy.KEEP_LAST, durability=DurabilityPolicy.VOLATILE)


def declare(node: Any, name: str, default: Any, description: str,
            value_range: Optional[Tuple[float, float]] = None, read_only: bool = False) -> Any:
    """Declare a parameter with its descriptor and return its (possibly overridden) value.

    A float with a range is checked by rclpy against the range; NaN/inf raise ValueError here
    (rclpy's range check lets NaN through).
    """
    d = ParameterDescriptor(description=description, read_only=read_only)
    if value_range is not None:
        d.floating_point_range = [FloatingPointRange(from_value=float(value_range[0]),
                                                     to_value=float(value_range[1]))]
    value = node.declare_parameter(name, default, d).value
    if isinstance(value, float) and not math.isfinite(value):
        raise ValueError(f'parameter {name} must be finite, got {value}')
    return value


def reject_non_finite(params: Iterable[Any]) -> SetParametersResult:
    """Set-parameters check: refuse NaN/inf doubles (the ranges are rclpy's job)."""
    for p in params:
        v = p.value
        if isinstance(v, float) and not math.isfinite(v):
            return SetParametersResult(successful=False, reason=f'{p.name} must be finite')
    return SetParametersResult(successful=True)


def finish_node(node: Any) -> None:
    """Last words of a node before destroy_node(): a driver's close() (torque off, ports) and
    a bridge's log_stats(), where it has them."""
    for final in ('close', 'log_stats'):
        if hasattr(node, final):
            getattr(node, final)()


def run_node(factory: Callable[[], Any], label: str, args: Optional[list] = None) -> int:
    """The main() of a node, as in ros2/demos: init, spin (or the node's own run(executor)
    loop, for drivers that pace themselves), and on Ctrl-C or external shutdown
    finish_node(), destroy_node() and try_shutdown(). A ValueError or FileNotFoundError from
    the constructor (invalid parameters) prints '<label>: error: ...' and returns 2."""
    import rclpy
    from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
    rclpy.init(args=args)
    node = None
    code = 0
    try:
        node = factory()
        if hasattr(node, 'run'):
            executor = SingleThreadedExecutor()
            executor.add_node(node)
            node.run(executor)
        else:
            rclpy.spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except (ValueError, FileNotFoundError) as e:
        print(f'{label}: error: {e}', flush=True)
        code = 2
    finally:
        if node is not None:
            finish_node(node)
            node.destroy_node()
        rclpy.try_shutdown()
    return code


class InterfacePublishers:
    """The driver side of the robot interface (docs/robot_interface.md): its publishers on a
    node, and the packing of one tick's arrays into its messages, frames included. Shared by
    every driver (the sim bridge, the Dynamixel driver) so that they publish alike."""

    def __init__(self, node: Any, legs: Sequence[str], joint_names: Sequence[str]) -> None:
        from diagnostic_msgs.msg import DiagnosticArray
        from geometry_msgs.msg import PoseStamped, WrenchStamped
        from sensor_msgs.msg import Imu, JointState
        self._types = dict(joint_state=JointState, wrench=WrenchStamped, imu=Imu,
                           pose=PoseStamped)
        self.legs, self.joint_names = tuple(legs), list(joint_names)
        q = INTERFACE_QOS
        self.joint_states = node.create_publisher(JointState, '/joint_states', q)
        self.wrench = {leg: node.create_publisher(WrenchStamped, f'/feet/{leg}/wrench', q)
                       for leg in self.legs}
        self.imu = node.create_publisher(Imu, '/imu', q)
        self.pose = node.create_publisher(PoseStamped, '/body/pose', q)
        self.diagnostics = node.create_publisher(DiagnosticArray, '/diagnostics', 10)

    def publish_joints(self, stamp: Any, position, velocity, effort) -> None:
        js = self._types['joint_state'](
            name=self.joint_names, position=list(position), velocity=list(velocity),
            effort=list(effort))
        js.header.stamp = stamp
        self.joint_states.publish(js)

    def publish_feet(self, stamp: Any, force, torque) -> None:
        """force, torque: (legs, 3) in each {leg}_foot frame, the load convention."""
        for k, leg in enumerate(self.legs):
            w = self._types['wrench']()
            w.header.stamp, w.header.frame_id = stamp, f'{leg}_foot'
            f, t = w.wrench.force, w.wrench.torque
            f.x, f.y, f.z = (float(v) for v in force[k])
            t.x, t.y, t.z = (float(v) for v in torque[k])
            self.wrench[leg].publish(w)

    def publish_imu(self, stamp: Any, quat_wxyz, gyro, accel) -> None:
        imu = self._types['imu']()
        imu.header.stamp, imu.header.frame_id = stamp, 'base_link'
        o, g, a = imu.orientation, imu.angular_velocity, imu.linear_acceleration
        o.w, o.x, o.y, o.z = (float(v) for v in quat_wxyz)
        g.x, g.y, g.z = (float(v) for v in gyro)
        a.x, a.y, a.z = (float(v) for v in accel)
        self.imu.publish(imu)

    def publish_pose(self, stamp: Any, position, quat_wxyz) -> None:
        pose = self._types['pose']()
        pose.header.stamp, pose.header.frame_id = stamp, 'world'
        p, r = pose.pose.position, pose.pose.orientation
        p.x, p.y, p.z = (float(v) for v in position)
        r.w, r.x, r.y, r.z = (float(v) for v in quat_wxyz)
        self.pose.publish(pose)
