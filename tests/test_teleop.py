"""The teleops in the project's own install (issue 31.3), each against a planner node alone
whose speed limit is set to 0.08 m/s (read, not copied): the keyboard sends TwistStamped in
base_link at half of it on `i` and shows the planner's answers to a gait and a stand-up; the
Joy node walks while the enable button is held and refuses a message with too few axes."""
import re
import subprocess
import sys
import time

from hexapod_interface.ros_interface import INTERFACE_QOS
import pytest

pytestmark = pytest.mark.ros


def test_keys_drive_the_planner_within_its_own_limits(procs, ros_probe, ros_env):
    from geometry_msgs.msg import TwistStamped
    procs.start('planner', [sys.executable, '-m', 'hexapod_gait_planner.planner_node',
                            '--ros-args', '-p', 'wait_for_legs:=false', '-p',
                            'cmd_vel_stamped:=true', '-p', 'stand_sit:=true', '-p',
                            'max_linear_speed:=0.08'])
    got = []
    ros_probe.node.create_subscription(TwistStamped, '/cmd_vel', got.append, INTERFACE_QOS)
    teleop = subprocess.Popen([sys.executable, '-m', 'hexapod_teleop.keyboard'], env=ros_env,
                              stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                              stderr=subprocess.STDOUT, text=True)
    try:
        assert ros_probe.spin_until(lambda: got or teleop.poll() is not None, 1.0) is False
        teleop.stdin.write('i')
        teleop.stdin.flush()
        assert ros_probe.spin_until(lambda: len(got) >= 3 or teleop.poll() is not None, 30)
        for key in 'gt':
            teleop.stdin.write(key)
            teleop.stdin.flush()
            time.sleep(1.0)
        out, _ = teleop.communicate('\x04', timeout=30)      # Ctrl-D: quit
    finally:
        if teleop.poll() is None:
            teleop.kill()
            teleop.wait()
    assert teleop.returncode == 0, out
    assert got[0].header.frame_id == 'base_link'
    assert got[0].twist.linear.x == pytest.approx(0.04), out     # 50 % of the planner's
    assert '(0.08 m/s, 0.5 rad/s)' in out and 'u i o' in out, out  # the table shown
    assert re.search(r'gait ripple(: set| refused)', out), out     # the planner's answers
    assert 'stand_up: stand-up refused: no joint states yet' in out, out


def test_the_joy_node_walks_on_a_held_enable_and_refuses_a_short_message(procs, ros_probe):
    from geometry_msgs.msg import TwistStamped
    from sensor_msgs.msg import Joy
    procs.start('planner', [sys.executable, '-m', 'hexapod_gait_planner.planner_node',
                            '--ros-args', '-p', 'wait_for_legs:=false', '-p',
                            'cmd_vel_stamped:=true', '-p', 'max_linear_speed:=0.08'])
    procs.start('joy', [sys.executable, '-m', 'hexapod_teleop.joy_node'])
    got = []
    ros_probe.node.create_subscription(TwistStamped, '/cmd_vel', got.append, INTERFACE_QOS)
    pub = ros_probe.node.create_publisher(Joy, '/joy', 10)
    short = Joy(axes=[0.0, 1.0], buttons=[0] * 11)
    full = Joy(axes=[0.0, 1.0] + [0.0] * 6, buttons=[0, 0, 0, 0, 1] + [0] * 6)   # LB held
    deadline = time.monotonic() + 30
    while not got and time.monotonic() < deadline:
        pub.publish(short)
        ros_probe.spin_until(lambda: False, 0.2)
        if 'the planner\'s limits' in procs.log_text('joy'):
            pub.publish(full)
        ros_probe.spin_until(lambda: bool(got), 0.2)
    assert got and got[0].twist.linear.x == pytest.approx(0.04), \
        procs.log_text('joy')                                            # 0.5 x 0.08 m/s
    # a short message refused, said once it has reached the node (the ones sent before its
    # subscription was matched never did)
    deadline = time.monotonic() + 30
    while 'Joy refused' not in procs.log_text('joy') and time.monotonic() < deadline:
        pub.publish(short)
        ros_probe.spin_until(lambda: False, 0.2)
    log = procs.log_text('joy')
    assert 'Joy refused: 2 axes and 11 buttons; this mapping uses 5 axes and 8 buttons' \
        in log, log


def test_ctrl_c_in_a_terminal_sends_a_stop_and_quits(procs, ros_probe, ros_env):
    """On a pseudo-terminal (cbreak mode, its settings restored after): Ctrl-C (SIGINT) still
    sends the stop (rclpy's own handler would have shut the context down first)."""
    import os
    import pty
    import select
    import signal
    import termios
    from geometry_msgs.msg import TwistStamped
    procs.start('planner', [sys.executable, '-m', 'hexapod_gait_planner.planner_node',
                            '--ros-args', '-p', 'wait_for_legs:=false', '-p',
                            'cmd_vel_stamped:=true'])
    got = []
    ros_probe.node.create_subscription(TwistStamped, '/cmd_vel', got.append, INTERFACE_QOS)
    master, slave = pty.openpty()
    before = termios.tcgetattr(slave)
    teleop = subprocess.Popen([sys.executable, '-m', 'hexapod_teleop.keyboard'], env=ros_env,
                              stdin=slave, stdout=slave, stderr=slave)
    out = []

    def read(until) -> None:
        deadline = time.monotonic() + 20
        while not until() and time.monotonic() < deadline:
            ros_probe.spin_until(lambda: False, 0.05)
            if select.select([master], [], [], 0.05)[0]:
                out.append(os.read(master, 4096).decode(errors='replace'))
    try:
        read(lambda: 'Ctrl-C' in ''.join(out))      # the table is shown
        os.write(master, b'i')
        read(lambda: any(m.twist.linear.x > 0 for m in got))
        teleop.send_signal(signal.SIGINT)
        read(lambda: 'quit: stop sent' in ''.join(out) and got[-1].twist.linear.x == 0.0)
        assert teleop.wait(timeout=20) == 0, ''.join(out)
    finally:
        if teleop.poll() is None:
            teleop.kill()
            teleop.wait()
        after = termios.tcgetattr(slave)
        os.close(master)
        os.close(slave)
    assert got[-1].twist.linear.x == 0.0 and 'quit: stop sent' in ''.join(out), ''.join(out)
    assert after == before          # the terminal given back as it was
