"""A deliberately wrong driver for the conformance suite's own tests: publishes 18 joint states
at 20 Hz and echoes commands into them, but offers no foot wrenches, IMU or pose."""
import time

from hexapod_description.robot import JOINT_NAMES
from hexapod_interface.ros_interface import INTERFACE_QOS, run_node
from rclpy.node import Node
from sensor_msgs.msg import JointState


class Broken(Node):

    def __init__(self) -> None:
        super().__init__('broken_driver')
        self.q = [0.0] * len(JOINT_NAMES)
        self.pub = self.create_publisher(JointState, '/joint_states', INTERFACE_QOS)
        self.create_subscription(JointState, '/joint_commands', self._cmd, INTERFACE_QOS)
        self.create_timer(0.05, self._tick)

    def _cmd(self, msg):
        for n, p in zip(msg.name, msg.position):
            if n in JOINT_NAMES:
                self.q[JOINT_NAMES.index(n)] = p      # no validation at all

    def _tick(self):
        self.pub.publish(JointState(name=list(JOINT_NAMES), position=self.q,
                                    velocity=[0.0] * 18, effort=[0.0] * 18))
        time.sleep(0)


if __name__ == '__main__':
    raise SystemExit(run_node(Broken, 'broken_driver'))
