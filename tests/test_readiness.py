"""The start-up gate (ros_interface.ReadinessGate): a node announces on /graph/ready only
once its own ends of every pair are matched, and a leg opens /joint_states (the lockstep
driver's sign that it listens) only once its other endpoints are matched."""
import sys
import time

from geometry_msgs.msg import WrenchStamped
from hexapod_interface.ros_interface import INTERFACE_QOS, READY_LISTEN_QOS, READY_TOPIC
from hexapod_msgs.msg import LegTarget
import pytest
from sensor_msgs.msg import JointState
from std_msgs.msg import String

pytestmark = pytest.mark.ros


def _listen(probe):
    heard = []
    probe.node.create_subscription(String, READY_TOPIC,
                                   lambda m: heard.append((time.monotonic(), m.data)),
                                   READY_LISTEN_QOS)
    return heard


def test_recorder_is_ready_once_it_hears_every_publisher_and_says_so_repeatedly(
        tmp_path, procs, ros_probe):
    heard = _listen(ros_probe)
    procs.start('recorder', [sys.executable, '-m', 'hexapod_recording.recorder_node',
                             '--ros-args', '-p', f'output:={tmp_path / "bag"}',
                             '-p', "topic_types:=['/joint_states:sensor_msgs/msg/JointState']",
                             '-p', "wait_for_publishers:=['/joint_states:2']"])
    node = ros_probe.node
    first = node.create_publisher(JointState, '/joint_states', INTERFACE_QOS)
    assert ros_probe.spin_until(lambda: first.get_subscription_count() >= 1, 30), \
        procs.log_text('recorder')
    # one of the two publishers it waits for: not ready
    ros_probe.spin_until(lambda: heard, 3.0)
    assert not heard, heard
    node.create_publisher(JointState, '/joint_states', INTERFACE_QOS)
    assert ros_probe.spin_until(lambda: heard, 30), procs.log_text('recorder')
    assert heard[0][1] == '/recorder'
    # announced again every second, for readers that missed the latched sample
    ros_probe.spin_until(lambda: len(heard) >= 3, 10)
    assert len(heard) >= 3 and heard[2][0] - heard[0][0] > 1.5, heard


def test_a_leg_opens_its_tick_topic_only_once_its_target_and_wrench_are_matched(
        procs, ros_probe):
    heard = _listen(ros_probe)
    node = ros_probe.node
    procs.start('leg', [sys.executable, '-m', 'hexapod_leg_controller.leg_node', '--ros-args',
                        '-r', '__node:=leg_lf', '-p', 'leg:=lf'])
    node.create_subscription(JointState, '/joint_commands', lambda m: None, INTERFACE_QOS)
    wrench = node.create_publisher(WrenchStamped, '/feet/lf/wrench', INTERFACE_QOS)
    ticks = node.create_publisher(JointState, '/joint_states', INTERFACE_QOS)
    assert ros_probe.spin_until(lambda: wrench.get_subscription_count() >= 1, 30), \
        procs.log_text('leg')
    # no planner (target publisher) yet: the leg does not listen to ticks, nor is it ready
    ros_probe.spin_until(lambda: False, 3.0)
    assert ticks.get_subscription_count() == 0 and not heard
    node.create_publisher(LegTarget, '/legs/lf/target', INTERFACE_QOS)
    assert ros_probe.spin_until(lambda: ticks.get_subscription_count() >= 1, 30), \
        procs.log_text('leg')
    assert ros_probe.spin_until(lambda: heard, 30), procs.log_text('leg')
    assert heard[0][1] == '/leg_lf'
