"""A driven run (issue 31.3, docs/driving.md): `driven: true` takes /cmd_vel (TwistStamped)
and the planner's services from any publisher, walks where it is sent, says what it was sent
and ends on Ctrl-C with its bag; a run not declared driven still fails on such a publisher;
Table 1's graphs are untouched."""
import re
import signal
import time

import experiment_runs
from hexapod_bringup.graph import expected_publishers, graph_parameters
from hexapod_experiment.experiment import load_experiment, parse_experiment
from hexapod_experiment.experiment import resolve_experiment, TABLE1
from hexapod_recording.bag import decode_topics
import pytest
from service_calls import call

# (the bridge's watchdog given 5 s, not 0.5: this test is of driving and Ctrl-C, the
# watchdog's own are the conformance suite's; beside the other lane CI saw a leg's commands
# stall 0.5 s, and a composed real-time graph's for 2 s once in three runs)
DRIVEN = dict(name='driven', scene='flat', mode='realtime', driven=True, duration=120.0,
              start_pose='lying', gait=dict(stroke=0.0, start_time=0.5),
              bridge=dict(command_timeout=5.0))


def test_table1_takes_no_command_and_a_driven_run_takes_them_all():
    for case in TABLE1:
        exp = load_experiment(resolve_experiment(case))
        planner = graph_parameters(exp)['gait_planner'][1]
        assert planner['cmd_vel_publishers'] == 0 and 'stand_sit' not in planner
        assert 'cmd_vel_stamped' not in planner and planner['lock_parameters']
        assert expected_publishers(exp, True)['/cmd_vel'] == 0
    exp = parse_experiment(DRIVEN)
    planner = graph_parameters(exp)['gait_planner'][1]
    assert planner['cmd_vel_publishers'] == -1 and planner['cmd_vel_stamped']
    assert planner['stand_sit'] and not planner['lock_parameters']
    assert '/cmd_vel' not in expected_publishers(exp, False)
    twist = parse_experiment(dict(DRIVEN, driven='Twist'))
    assert not graph_parameters(twist)['gait_planner'][1]['cmd_vel_stamped']


def test_hexapod_drive_runs_the_shipped_drive_experiment_by_default():
    from hexapod_cli.cli import build_parser
    args = build_parser().parse_args(['drive', '--duration', '5', '--twist'])
    assert args.config == 'drive' and args.duration == 5.0 and args.twist
    exp = load_experiment(resolve_experiment('drive'))
    assert exp.driven == 'TwistStamped' and exp.mode == 'realtime' and exp.live_parameters


def _twist(vx: float):
    from geometry_msgs.msg import TwistStamped
    msg = TwistStamped()
    msg.header.frame_id = 'base_link'
    msg.twist.linear.x = vx
    return msg


def _body_x(probe, seen: list):
    """A /body/pose subscription keeping the torso's x (world) in `seen`."""
    from geometry_msgs.msg import PoseStamped
    from hexapod_interface.ros_interface import INTERFACE_QOS
    return probe.node.create_subscription(
        PoseStamped, '/body/pose', lambda m: seen.append(m.pose.position.x), INTERFACE_QOS)


@pytest.mark.ros
@pytest.mark.realtime
def test_a_driven_run_walks_where_it_is_sent_and_ends_on_ctrl_c(tmp_path, ros_env,
                                                                ros_probe):
    from geometry_msgs.msg import TwistStamped
    from std_srvs.srv import Trigger
    xs: list = []
    _body_x(ros_probe, xs)
    pub = ros_probe.node.create_publisher(TwistStamped, '/cmd_vel', 10)
    proc, bag = experiment_runs.start(tmp_path, ros_env, DRIVEN)

    def alive() -> bool:
        return proc.poll() is None
    try:
        assert ros_probe.spin_until(lambda: xs or not alive(), 120), 'no /body/pose'
        start, deadline = xs[0], time.monotonic() + 90
        while alive() and xs[-1] - start < 0.05 and time.monotonic() < deadline:
            pub.publish(_twist(0.05))           # stood up, then walked forward
            ros_probe.spin_until(lambda: False, 0.1)
        assert xs[-1] - start >= 0.05, (start, xs[-1])
        sit, stand = (ros_probe.node.create_client(Trigger, name)    # a driven run's
                      for name in ('/sit_down', '/stand_up'))        # users may call them
        assert call(ros_probe, sit, Trigger.Request(), alive).success
        deadline = time.monotonic() + 60        # once it sat down, up again
        while not call(ros_probe, stand, Trigger.Request(), alive).success:
            assert time.monotonic() < deadline, 'never stood up again'
            ros_probe.spin_until(lambda: False, 0.5)
        proc.send_signal(signal.SIGINT)
        out, err = proc.communicate(timeout=60)
    except AssertionError as e:         # with what the run said (why it ended, if it did)
        if alive():
            proc.kill()
        out, err = proc.communicate(timeout=30)
        raise AssertionError(f'{e}\nthe run said:\n{out}{err}') from None
    finally:
        if alive():
            proc.kill()
            proc.wait()
    text = out + err
    assert proc.returncode == 0, text
    assert 'ended by Ctrl-C' in text and re.search(r'\d+ /stand_up call', text) and \
        '1 /sit_down call' in text, text
    # by the probe (the graph's goal follower is a publisher too, silent in a driven run)
    assert '/cmd_vel (vx 0.05..0.05 m/s' in text and '/pytest_probe' in text, text
    poses = decode_topics(bag, ['/body/pose', '/cmd_vel'])
    assert poses['/cmd_vel'], 'the commands are in the bag'
    path = [m.pose.position for _, m in poses['/body/pose']]
    far = max(path, key=lambda p: p.x)      # the walk the probe saw (sitting down and
    assert far.x - path[0].x >= 0.05 and abs(far.y - path[0].y) < 0.03, \
        (path[0], far, path[-1])            # standing up again may shift the body back)


@pytest.mark.ros
@pytest.mark.realtime       # the intruder's node name comes with discovery, in wall time
def test_a_run_not_driven_fails_on_a_cmd_vel_publisher(tmp_path, ros_env, ros_probe):
    from geometry_msgs.msg import TwistStamped
    cfg = {k: v for k, v in DRIVEN.items() if k not in ('driven', 'start_pose')}
    proc, bag = experiment_runs.start(tmp_path, ros_env, dict(cfg, name='not_driven'))
    xs: list = []
    _body_x(ros_probe, xs)
    try:
        assert ros_probe.spin_until(lambda: xs or proc.poll() is not None, 120)
        pub = ros_probe.node.create_publisher(TwistStamped, '/cmd_vel', 10)
        deadline = time.monotonic() + 60
        while proc.poll() is None and time.monotonic() < deadline:
            pub.publish(_twist(0.05))
            ros_probe.spin_until(lambda: False, 0.1)
        out, err = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    assert proc.returncode == 1
    assert 'foreign publisher' in out + err and '/cmd_vel' in out + err, out + err
