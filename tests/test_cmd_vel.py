"""/cmd_vel as ROS 2 Jazzy users send it (issue 22.7): the planner node alone, ticked by this
test's /joint_states, takes geometry_msgs/TwistStamped (cmd_vel_stamped) in base_link,
refuses another frame and nonsense, and follows a command within its limits."""
import sys

from geometry_msgs.msg import TwistStamped
from hexapod_description.robot import JOINT_NAMES
from hexapod_interface.ros_interface import INTERFACE_QOS
from hexapod_msgs.msg import LegTarget
import pytest
from sensor_msgs.msg import JointState

pytestmark = pytest.mark.ros


def _walk(procs, probe, commands, ticks=200, **params):
    """Start the planner, tick it `ticks` times at 20 Hz sim time, sending commands[k] (a
    (vx, frame) or None) before tick k; returns lf's targets, one per tick."""
    argv = [sys.executable, '-m', 'hexapod_gait_planner.planner_node', '--ros-args',
            '-p', 'wait_for_legs:=false', '-p', 'cmd_vel_stamped:=true',
            '-p', 'cmd_vel_timeout:=1000.0']
    for k, v in params.items():
        argv += ['-p', f'{k}:={v}']
    procs.start('planner', argv)
    node = probe.node
    got = []
    sub = node.create_subscription(LegTarget, '/legs/lf/target', got.append, INTERFACE_QOS)
    ticks_pub = node.create_publisher(JointState, '/joint_states', INTERFACE_QOS)
    cmd = node.create_publisher(TwistStamped, '/cmd_vel', 10)
    # matched both ways: a volatile target published before this reader matched is lost
    assert probe.spin_until(lambda: ticks_pub.get_subscription_count() >= 1 and
                            cmd.get_subscription_count() >= 1 and
                            sub.get_publisher_count() >= 1, 30), procs.log_text('planner')
    for k in range(ticks):
        c = commands(k)
        if c is not None:
            msg = TwistStamped()
            msg.header.frame_id = c[1]
            msg.twist.linear.x = c[0]
            # whether the planner takes it before or after this tick is its own affair:
            # the assertions below hold either way
            cmd.publish(msg)
        js = JointState(name=list(JOINT_NAMES), position=[0.0] * 18)
        js.header.stamp.sec, js.header.stamp.nanosec = divmod(k * 50_000_000, 1_000_000_000)
        ticks_pub.publish(js)
        assert probe.spin_until(lambda: len(got) > k, 10), procs.log_text('planner')
    return got


def test_a_stamped_command_is_followed_within_its_limits(procs, ros_probe):
    # 0.04 m/s, from the configured 0.015 m/s walk, at 0.01 m/s^2: 2.5 s to get there
    targets = _walk(procs, ros_probe, lambda k: (0.04, 'base_link') if k >= 20 else None,
                    max_linear_accel=0.01)
    strokes = [t.stroke for t in targets]
    assert strokes[0] == pytest.approx(0.015)
    assert max(strokes) == pytest.approx(0.04, abs=1e-9)       # the stroke of 0.04 m/s
    # a stroke is latched at each lift-off: it grew with the ramp, never faster than it
    rising = sorted(set(round(s, 9) for s in strokes))
    assert len(rising) >= 3, rising


def test_another_frame_and_nonsense_are_refused(procs, ros_probe):
    targets = _walk(procs, ros_probe, lambda k: ((0.04, 'odom') if k % 2 else (1e308, ''))
                    if k >= 20 else None, ticks=120)
    assert {round(t.stroke, 9) for t in targets} == {0.015}    # the configured walk only
    assert 'refused' in procs.log_text('planner')
