"""Trivial lockstep controller: answers every /joint_states with /joint_commands that hold a
posture (the first joint state it received, or the `positions` parameter), stamped with the
state's time. Used by benchmarks and tests as the cheapest possible graph."""
from hexapod_interface.ros_interface import INTERFACE_QOS, run_node
from hexapod_interface.topics import JOINT_COMMANDS, JOINT_STATES, relative
from rclpy.node import Node
from rcl_interfaces.msg import ParameterDescriptor
from sensor_msgs.msg import JointState


class PostureHold(Node):

    def __init__(self) -> None:
        super().__init__('posture_hold')
        self.positions = list(self.declare_parameter(
            'positions', [0.0], ParameterDescriptor(
                description='18 joint targets (JOINT_NAMES order); [0.0]: hold the first '
                            'received joint state', read_only=True)).value)
        self.pub = self.create_publisher(JointState, relative(JOINT_COMMANDS), INTERFACE_QOS)
        self.create_subscription(JointState, relative(JOINT_STATES), self._on_state, INTERFACE_QOS)
        self.names = None

    def _on_state(self, msg: JointState) -> None:
        if self.names is None:
            self.names = list(msg.name)
            if len(self.positions) != len(self.names):
                self.positions = list(msg.position)
        cmd = JointState()
        cmd.header.stamp = msg.header.stamp
        cmd.name = self.names
        cmd.position = self.positions
        self.pub.publish(cmd)


def main(args=None) -> int:
    return run_node(PostureHold, 'posture_hold', args)


if __name__ == '__main__':
    raise SystemExit(main())
