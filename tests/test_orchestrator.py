"""The orchestrator end to end: run, record, read back independently, replay, re-drive, and
what happens when a node dies or the recorder is killed."""
import contextlib
import os
from pathlib import Path
import signal
import subprocess
import sys
import time

from geometry_msgs.msg import PoseStamped
from hexapod_recording.bag import bag_info, recover, scan_mcap
from hexapod_recording.recorder_node import RECORD_QOS
from hexapod_description.robot import LEGS
from hexapod_interface.ros_interface import INTERFACE_QOS, ReadinessGate
from mcap_ros2.reader import read_ros2_messages
import pytest
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState
import yaml

pytestmark = pytest.mark.ros

# what a run records, written out here (ARCHITECTURE.md's robot interface, the simulator's
# additions, the planner <-> leg topics and the state publisher's), not derived from the code
RECORDED = {
    '/joint_states': 'sensor_msgs/msg/JointState',
    '/joint_commands': 'sensor_msgs/msg/JointState',
    '/body/pose': 'geometry_msgs/msg/PoseStamped', '/imu': 'sensor_msgs/msg/Imu',
    '/diagnostics': 'diagnostic_msgs/msg/DiagnosticArray', '/clock': 'rosgraph_msgs/msg/Clock',
    '/sim/feet': 'hexapod_msgs/msg/FeetGroundTruth',
    '/sim/foot_loads': 'hexapod_msgs/msg/FootLoads',
    '/sim/joint_work': 'hexapod_msgs/msg/JointWork',
    '/robot_description': 'std_msgs/msg/String', '/tf': 'tf2_msgs/msg/TFMessage',
    '/tf_static': 'tf2_msgs/msg/TFMessage', '/odom': 'nav_msgs/msg/Odometry',
    **{f'/feet/{leg}/wrench': 'geometry_msgs/msg/WrenchStamped' for leg in LEGS},
    **{f'/legs/{leg}/target': 'hexapod_msgs/msg/LegTarget' for leg in LEGS},
    **{f'/legs/{leg}/state': 'hexapod_msgs/msg/LegState' for leg in LEGS},
}

CLI = [sys.executable, '-m', 'hexapod_cli.cli', '-q']


def _config(tmp_path, **over):
    cfg = dict(name='short', scene='flat', duration=3.0, gait=dict(start_time=0.5),
               legs=dict(adaptive=True))
    cfg.update(over)
    path = tmp_path / f'{cfg["name"]}.yaml'
    path.write_text(yaml.safe_dump(cfg))
    return path


def _run(tmp_path, ros_env, name='short', timeout=180, **over):
    """A run of _config, composed (what is tested of it is its bag; the tests of processes
    start their own: _run_until_recording)."""
    bag = tmp_path / f'bag_{name}'
    out = subprocess.run([*CLI, 'run', str(_config(tmp_path, name=name, **over)), '--bag',
                          str(bag), '--composed'], env=ros_env, capture_output=True,
                         text=True, timeout=timeout)
    return out, bag


@pytest.fixture(scope='module')
def short_bag(tmp_path_factory):
    """One short run shared by the read-back, replay and re-drive tests."""
    tmp = tmp_path_factory.mktemp('run')
    # no ROS_DOMAIN_ID: the orchestrator locks a free one itself
    env = {k: v for k, v in os.environ.items() if k != 'ROS_DOMAIN_ID'}
    env['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
    out, bag = _run(tmp, env)
    assert out.returncode == 0, out.stdout + out.stderr
    return bag


def test_run_bag_decodes_completely_with_an_independent_reader(short_bag):
    files = list(short_bag.glob('*.mcap'))
    assert len(files) == 1 and (short_bag / 'metadata.yaml').exists()
    counts, types = {}, {}
    for m in read_ros2_messages(str(files[0])):
        counts[m.channel.topic] = counts.get(m.channel.topic, 0) + 1
        types[m.channel.topic] = m.schema.name
        assert m.ros_msg is not None
    ticks = int(round(3.0 * 20)) + 1
    assert types == RECORDED
    for topic in ['/clock', '/joint_states', '/body/pose', '/imu', '/sim/feet',
                  '/sim/joint_work', '/odom'] + [
            f'/feet/{leg}/wrench' for leg in LEGS] + [
            f'/legs/{leg}/{k}' for leg in LEGS for k in ('target', 'state')]:
        assert counts[topic] == ticks, topic
    assert counts['/joint_commands'] == 6 * ticks
    assert counts['/tf'] == ticks           # the state publisher: one tree a tick
    assert counts['/tf_static'] == counts['/robot_description'] == 1
    meta = yaml.safe_load((short_bag / 'metadata.yaml').read_text())['rosbag2_bagfile_information']
    assert meta['version'] == 9 and meta['storage_identifier'] == 'mcap'
    assert meta['message_count'] == sum(counts.values())
    assert yaml.safe_load(meta['custom_data']['config'])['name'] == 'short'
    assert meta['custom_data']['revision']
    qos = {t['topic_metadata']['name']: t['topic_metadata']['offered_qos_profiles']
           for t in meta['topics_with_message_count']}
    assert qos['/joint_states'][0]['reliability'] == 'reliable'
    # latched topics recorded as latched: a player offers them to late subscribers again
    for topic in ('/robot_description', '/tf_static'):
        assert qos[topic][0]['durability'] == 'transient_local', topic
    assert qos['/tf'][0]['durability'] == 'volatile'


def test_the_recorded_tf_is_the_model_of_the_recorded_joints_and_pose(short_bag):
    """Read with the mcap library: every /tf is the URDF's kinematics of that tick's
    /joint_states, under world -> odom -> base_link from its /odom and /body/pose (REP-105,
    base_link where the truth is), and /robot_description is the URDF itself."""
    from hexapod_state_publisher.state import inverse
    from hexapod_description.mjcf import build_urdf
    from hexapod_description.robot_state import RobotStateModel, Transform
    import numpy as np
    model = RobotStateModel(build_urdf())
    by_tick = {}
    urdf = None
    for m in read_ros2_messages(str(next(short_bag.glob('*.mcap')))):
        msg, topic = m.ros_msg, m.channel.topic
        if topic == '/robot_description':
            urdf = msg.data
        elif topic in ('/tf', '/joint_states', '/body/pose', '/odom'):
            stamp = (msg.transforms[0].header if topic == '/tf' else msg.header).stamp
            by_tick.setdefault(stamp.sec * 10**9 + stamp.nanosec, {})[topic] = msg
    assert urdf == build_urdf()
    assert len(by_tick) == 61
    for tick in by_tick.values():
        js, pose, tf, odom = (tick[t] for t in ('/joint_states', '/body/pose', '/tf', '/odom'))
        p, r = pose.pose.position, pose.pose.orientation
        base = Transform('world', 'base_link', np.array([p.x, p.y, p.z]),
                         np.array([r.w, r.x, r.y, r.z]))
        p, r = odom.pose.pose.position, odom.pose.pose.orientation
        estimate = Transform('odom', 'base_link', np.array([p.x, p.y, p.z]),
                             np.array([r.w, r.x, r.y, r.z]))
        want = [base.then(inverse(estimate)), estimate] + model.transforms(
            dict(zip(js.name, js.position)))
        assert [(t.header.frame_id, t.child_frame_id) for t in tf.transforms] == [
            (w.parent, w.child) for w in want]
        for t, w in zip(tf.transforms, want):
            v, q = t.transform.translation, t.transform.rotation
            assert np.allclose([v.x, v.y, v.z], w.translation, atol=1e-12)
            assert np.allclose([q.w, q.x, q.y, q.z], w.rotation, atol=1e-12)


def test_info_prints_the_summary(short_bag):
    out = subprocess.run([*CLI, 'info', str(short_bag)], capture_output=True, text=True,
                         timeout=60)
    assert out.returncode == 0
    assert '/joint_states' in out.stdout and 'sensor_msgs/msg/JointState' in out.stdout
    assert 'name: short' in out.stdout and 'duration: 3.000 s' in out.stdout


@pytest.mark.realtime       # paced by the wall clock at rate 2, timed by this process
def test_replay_publishes_every_message_in_order_with_its_timing(short_bag, procs, ros_probe):
    got = {'/joint_states': [], '/body/pose': [], '/clock': []}
    node = ros_probe.node
    subs = [node.create_subscription(cls, topic, lambda m, t=topic: got[t].append(
        (time.monotonic(), m)), RECORD_QOS) for topic, cls in (
            ('/joint_states', JointState), ('/body/pose', PoseStamped), ('/clock', Clock))]
    # the probe says when its side is matched; the replay waits for that
    ReadinessGate(node, lambda: [(s, 1) for s in subs])
    procs.start('replay', [*CLI, 'replay', str(short_bag), '--rate', '2.0', '--topics',
                           '/joint_states', '/body/pose', '/clock', '--wait-subscribers', '1',
                           '--wait-ready', node.get_fully_qualified_name()])
    ticks = 61
    assert ros_probe.spin_until(lambda: all(len(v) >= ticks for v in got.values()), 60), \
        (procs.log_text('replay'), {k: len(v) for k, v in got.items()})
    ros_probe.spin_until(lambda: False, 0.3)
    for topic, msgs in got.items():
        assert len(msgs) == ticks, topic
        stamps = [(m.clock if topic == '/clock' else m.header.stamp) for _, m in msgs]
        ns = [s.sec * 10**9 + s.nanosec for s in stamps]
        assert ns == sorted(ns) and ns[0] == 0 and ns[-1] == 3 * 10**9
    # relative timing at rate 2: 50 ms of sim time every 25 ms of wall time
    wall = [w for w, _ in got['/joint_states']]
    span = wall[-1] - wall[0]
    assert span == pytest.approx(3.0 / 2.0, abs=0.25)
    # each message at its time or later (this process, beside other tests, takes them when
    # it gets round to it): the lateness from the schedule that fits the earliest arrivals
    late = [w - k * 0.025 for k, w in enumerate(wall)]
    late = [x - min(late) for x in late]
    assert sorted(late)[len(late) // 2] < 0.05, late


def test_replay_waiting_for_subscribers_alone_loses_no_first_message(
        short_bag, procs, ros_probe):
    """Without --wait-ready the replay's clock starts once its first instant is acknowledged
    by every matched subscriber: a subscriber whose side matches late still gets all."""
    got = []
    ros_probe.node.create_subscription(Clock, '/clock', lambda m: got.append(
        m.clock.sec * 10**9 + m.clock.nanosec), RECORD_QOS)
    procs.start('replay', [*CLI, 'replay', str(short_bag), '--rate', '4.0', '--topics',
                           '/clock', '--wait-subscribers', '1'])
    assert ros_probe.spin_until(lambda: procs.procs['replay'].poll() is not None, 60)
    ros_probe.spin_until(lambda: len(got) >= 61, 5)
    assert procs.procs['replay'].returncode == 0, procs.log_text('replay')
    assert got == [k * 50_000_000 for k in range(61)]


def test_replay_loop_starts_again_at_the_end(short_bag, procs, ros_probe):
    got = []
    node = ros_probe.node
    sub = node.create_subscription(Clock, '/clock', lambda m: got.append(
        m.clock.sec * 10**9 + m.clock.nanosec), RECORD_QOS)
    ReadinessGate(node, lambda: [(sub, 1)])
    procs.start('replay', [*CLI, 'replay', str(short_bag), '--rate', '10.0', '--topics',
                           '/clock', '--loop', '--wait-subscribers', '1', '--wait-ready',
                           node.get_fully_qualified_name()])
    # each pass: 61 ticks, 0 to 3 s of sim time in 0.3 s of wall time
    assert ros_probe.spin_until(lambda: sum(1 for a, b in zip(got, got[1:]) if b < a) >= 2,
                                30), (procs.log_text('replay'), len(got))
    restarts = [k + 1 for k, (a, b) in enumerate(zip(got, got[1:])) if b < a]
    first = got[restarts[0]:restarts[1]]
    assert first == [k * 50_000_000 for k in range(61)]      # a whole pass, in order
    assert procs.dead() == []


def test_replay_offers_the_robot_model_latched_to_a_late_subscriber(
        short_bag, procs, ros_probe):
    from hexapod_description.mjcf import build_urdf
    from hexapod_interface.ros_interface import LATCHED_QOS
    from std_msgs.msg import String
    # the 3 s bag at half speed: its one /robot_description goes out at the start
    procs.start('replay', [*CLI, 'replay', str(short_bag), '--topics', '/robot_description',
                           '/clock', '--rate', '0.5'])
    node = ros_probe.node
    # once the replay is 1 s of sim time in (its /clock is heard), subscribe: only a latched
    # sample can reach a subscriber that joins after it was published
    clock = []
    node.create_subscription(Clock, '/clock', clock.append, RECORD_QOS)
    assert ros_probe.spin_until(lambda: len(clock) > 20, 30), procs.log_text('replay')
    got = []
    node.create_subscription(String, '/robot_description', got.append, LATCHED_QOS)
    assert ros_probe.spin_until(lambda: bool(got), 10), procs.log_text('replay')
    assert got[0].data == build_urdf()


def test_redrive_reproduces_the_recorded_commands(short_bag, ros_env):
    out = subprocess.run([*CLI, 'redrive', str(short_bag)], env=ros_env, capture_output=True,
                         text=True, timeout=180)
    assert out.returncode == 0, out.stdout + out.stderr
    assert '61 ticks, 61 recorded commands compared, 61 identical, 0 timeouts' in out.stdout


def test_redrive_detects_a_changed_controller(short_bag, tmp_path):
    from hexapod_bringup.replay import redrive
    res = redrive(short_bag, tmp_path / 'logs', legs_config=dict(adaptive=False))
    assert not res.ok and res.differences and res.identical > 0
    # standing, the only difference is the impedance: the loaded feet of the adaptive run
    # yield upwards by F / K (a fraction of a mm), which moves the ctr and fti joints of every
    # leg by under a milliradian and no tc joint
    import ast
    first = ast.literal_eval(res.differences[0].split(': ', 1)[1])
    assert sorted(first) == sorted(f'{leg}_{j}' for leg in LEGS for j in ('ctr', 'fti'))
    assert all(abs(a - b) < 1e-3 for a, b in first.values()), first


def test_report_from_a_bag(short_bag, tmp_path):
    out = subprocess.run([*CLI, 'report', str(short_bag), '--out', str(tmp_path / 'rep')],
                         capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    for f in ('report.md', 'fig4_posture.png', 'fig4_posture.svg', 'fig5_foot_lm.png',
              'metrics.yaml'):
        assert (tmp_path / 'rep' / f).stat().st_size > 0, f
    text = (tmp_path / 'rep' / 'report.md').read_text()
    assert '| short |' in text              # adaptive, default impedance: no parameters
    for f in ('fig4_posture.png', 'fig5_foot_lm.png'):   # PNG width and height (IHDR)
        head = (tmp_path / 'rep' / f).read_bytes()[:24]
        w, h = int.from_bytes(head[16:20], 'big'), int.from_bytes(head[20:24], 'big')
        assert head[:8] == b'\x89PNG\r\n\x1a\n' and w >= 600 and h >= 400, (f, w, h)
    metrics = yaml.safe_load((tmp_path / 'rep' / 'metrics.yaml').read_text())['short']
    assert 0.02 < metrics['distance'] < 0.06     # 2.5 s of walking at 15 mm/s


def _find_pid(pattern: str, domain: str) -> int:
    for d in Path('/proc').iterdir():
        if not d.name.isdigit():
            continue
        try:
            cmd = (d / 'cmdline').read_bytes().replace(b'\0', b' ').decode()
            env = (d / 'environ').read_bytes().split(b'\0')
        except OSError:
            continue
        if pattern in cmd and f'ROS_DOMAIN_ID={domain}'.encode() in env:
            return int(d.name)
    return 0


def _run_until_recording(tmp_path, ros_env, procs, name, node, *extra):
    """Start a long run; return (orchestrator process, bag, pid of `node`) once the bag holds
    data."""
    bag = tmp_path / f'bag_{name}'
    config = _config(tmp_path, name=name, duration=60.0)
    proc = procs.start('orchestrator', [*CLI, 'run', str(config), '--bag', str(bag), *extra])
    deadline = time.monotonic() + 90
    pid = 0
    while time.monotonic() < deadline and proc.poll() is None:
        pid = _find_pid(f'__node:={node}', ros_env['ROS_DOMAIN_ID'])
        mcap = list(bag.glob('*.mcap'))
        # about 2.5 kB a tick (with /odom and its tree): past 20 ticks
        if pid and mcap and mcap[0].stat().st_size > 50000:
            break
        time.sleep(0.2)
    assert pid, procs.log_text('orchestrator')
    return proc, bag, pid


def test_a_dead_leg_stops_the_run_names_it_and_keeps_the_bag(tmp_path, ros_env, procs):
    proc, bag, pid = _run_until_recording(tmp_path, ros_env, procs, 'dead', 'leg_rm')
    os.kill(pid, signal.SIGKILL)
    assert proc.wait(timeout=60) != 0
    log = procs.log_text('orchestrator')
    assert 'leg_rm died' in log and 'failed: leg_rm' in log, log
    info = bag_info(bag)
    assert info['topics']['/joint_states']['count'] > 10
    n = sum(1 for _ in read_ros2_messages(str(next(bag.glob('*.mcap')))))
    assert n == info['message_count']


def test_a_sigkilled_orchestrator_takes_its_graph_with_it_and_the_bag_is_closed(
        tmp_path, ros_env, procs):
    proc, bag, _ = _run_until_recording(tmp_path, ros_env, procs, 'orphan', 'leg_lf')
    domain = ros_env['ROS_DOMAIN_ID']
    nodes = ['sim_bridge', 'gait_planner', 'recorder'] + [f'leg_{leg}' for leg in LEGS]
    assert all(_find_pid(f'__node:={n}', domain) for n in nodes[:2])
    proc.send_signal(signal.SIGKILL)
    proc.wait(timeout=10)
    deadline = time.monotonic() + 20
    left = nodes
    while left and time.monotonic() < deadline:
        left = [n for n in nodes if _find_pid(f'__node:={n}', domain)]
        time.sleep(0.2)
    assert not left, left                       # every node died with its parent
    # the recorder closed the bag on its way out (no recovery needed)
    assert (bag / 'metadata.yaml').is_file()
    assert bag_info(bag)['topics']['/joint_states']['count'] > 10
    assert not list(Path('/tmp').glob(f'*{bag.name}*'))      # nothing of it in /tmp


def test_a_hung_leg_is_named(tmp_path, ros_env, procs):
    # --hang-timeout 8, not the default 10: the leg is named once the bridge's reports named
    # it for half of it, before the clock stuck for all of it (at 4 the stuck clock came
    # first once beside the other lane: the first report a lockstep timeout, 1 s, and more)
    proc, bag, pid = _run_until_recording(tmp_path, ros_env, procs, 'hung', 'leg_lr',
                                          '--hang-timeout', '8')
    os.kill(pid, signal.SIGSTOP)
    try:
        assert proc.wait(timeout=90) != 0
    finally:
        with contextlib.suppress(ProcessLookupError):   # the orchestrator ended it already
            os.kill(pid, signal.SIGCONT)
    log = procs.log_text('orchestrator')
    assert 'leg_lr hangs' in log and 'failed: leg_lr' in log, log
    assert bag_info(bag)['message_count'] > 0


@pytest.mark.realtime
def test_recorder_sigkill_leaves_a_recoverable_bag(tmp_path, procs, ros_probe):
    bag = tmp_path / 'killed'
    py = sys.executable
    rec = procs.start('recorder', [py, '-m', 'hexapod_recording.recorder_node', '--ros-args',
                                   '-p', f'output:={bag}', '-p', 'use_sim_time:=true',
                                   '-p', 'flush_period:=0.5'])
    procs.start('hold', [py, '-m', 'hexapod_sim_bridge.posture_hold'])
    procs.start('bridge', [py, '-m', 'hexapod_sim_bridge.bridge_node', '--ros-args',
                           '-p', 'mode:=realtime'])
    clock = []
    ros_probe.node.create_subscription(Clock, '/clock', clock.append, INTERFACE_QOS)
    assert ros_probe.spin_until(lambda: clock and clock[-1].clock.sec >= 4, 60), \
        procs.log_text('bridge')
    rec.send_signal(signal.SIGKILL)
    rec.wait(timeout=10)
    t_kill = clock[-1].clock.sec + clock[-1].clock.nanosec * 1e-9
    assert not (bag / 'metadata.yaml').exists()
    assert not scan_mcap(next(bag.glob('*.mcap'))).complete
    n = recover(bag).messages
    assert n > 0
    info = bag_info(bag)
    # everything older than about a second before the kill is in the bag (the recorder may
    # have started after the bridge: its first message is not what is checked)
    end = info['start'] + info['duration']
    assert end >= t_kill - 1.0 - 0.1, (end, t_kill)
    assert sum(1 for _ in read_ros2_messages(str(next(bag.glob('*.mcap'))))) == n
    out = subprocess.run([*CLI, 'info', str(bag)], capture_output=True, text=True, timeout=60)
    assert out.returncode == 0 and '/joint_states' in out.stdout


@pytest.mark.parametrize('text,key', [
    ('name: x\nduraton: 3\n', 'duraton'),
    ('name: x\nlegs: {omega: 300}\n', 'legs.omega'),
    ('name: x\nlegs: {zeta: fast}\n', 'legs.zeta'),
    ('name: x\nduration: -1\n', 'duration'),
    ('name: x\nmode: turbo\n', 'mode'),
    ('scene: flat\n', 'name'),
    ('name: [unclosed\n', 'not valid YAML'),
    ('name: x\nlegs: {omega_n: -1}\n', 'legs.omega_n'),
    ('name: x\nscene: moon\n', 'scene'),
    ('name: x\ngait: {gait: trot}\n', 'gait.gait'),
    ('name: x\ngait: {gait: ripple, stance_period: 1.0}\n', 'gait: ripple'),
])
def test_malformed_config_names_the_bad_key(tmp_path, text, key):
    path = tmp_path / 'bad.yaml'
    path.write_text(text)
    bags = tmp_path / 'bags'
    out = subprocess.run([*CLI, '--bags-dir', str(bags), 'run', str(path)],
                         capture_output=True, text=True, timeout=60)
    assert out.returncode == 2
    assert key in out.stderr and 'error' in out.stderr
    assert not bags.exists()                    # refused before anything was created


def test_missing_config_file(tmp_path):
    out = subprocess.run([*CLI, 'run', str(tmp_path / 'nope.yaml')], capture_output=True,
                         text=True, timeout=60)
    assert out.returncode == 2 and 'not found' in out.stderr
