"""The lockstep graph at speed: every bag complete tick by tick under load, alone on its
domain (foreign publishers and a domain held by another run are refused by name), and the
composed graph giving the bags of the multi-process one."""
import multiprocessing as mp
import os
import subprocess
import sys
import time

from hexapod_recording.bag import decode_topics, message_stamps
from hexapod_bringup.graph import expected_publishers, foreign_publishers, tick_topics
from hexapod_interface.topics import graph_types
from hexapod_bringup.session import DomainLock
from hexapod_experiment.experiment import parse_experiment
from hexapod_recording.ticks import incomplete_ticks
import pytest
import yaml

CLI = [sys.executable, '-m', 'hexapod_cli.cli', '-q']


def _hog(stop) -> None:
    x = 0
    while not stop.is_set():
        x = (x * 31 + 7) % 1_000_003


def _config(tmp_path, name, **over):
    cfg = dict(name=name, scene='paper_blocks', duration=2.0, gait=dict(start_time=0.5))
    cfg.update(over)
    path = tmp_path / f'{name}.yaml'
    path.write_text(yaml.safe_dump(cfg))
    return path


def _run(tmp_path, env, name, *extra, **over):
    bag = tmp_path / f'bag_{name}'
    out = subprocess.run([*CLI, 'run', str(_config(tmp_path, name, **over)), '--bag', str(bag),
                          *extra], env=env, capture_output=True, text=True, timeout=300)
    return out, bag


def test_foreign_publishers_are_named():
    exp = parse_experiment(dict(name='x'))
    expected = expected_publishers(exp, recorder_barrier=True)
    ours = {'/joint_commands': [f'/leg_{leg}' for leg in ('lf', 'lm', 'lr', 'rf', 'rm', 'rr')]}
    assert foreign_publishers(ours, expected) == []
    twice = {'/joint_commands': ours['/joint_commands'] + ['/leg_lf']}
    [problem] = foreign_publishers(twice, expected)
    assert '7 publishers' in problem and '/leg_lf twice' in problem
    [problem] = foreign_publishers({'/cmd_vel': ['/teleop']}, expected)
    assert '/cmd_vel' in problem and '/teleop' in problem


@pytest.mark.ros
@pytest.mark.parametrize('rate', [20.0, 500.0])
def test_every_tick_is_in_the_bag_beside_cpu_hogs(tmp_path, ros_env, rate):
    """One hog: in the suite the other worker's tests are the other (two hogs shared both
    cores with them for the 10-24 s these runs take; benchmarks/bench_lossless.py runs four,
    longer)."""
    ctx = mp.get_context('spawn')      # the test process has threads: no fork
    stop = ctx.Event()
    hog = ctx.Process(target=_hog, args=(stop,), daemon=True)
    hog.start()
    duration = 1.0 if rate > 100 else 2.0
    try:
        # 20 Hz a process per node, 500 Hz composed (both ways at both rates, longer:
        # benchmarks/bench_lossless.py)
        out, bag = _run(tmp_path, ros_env, f'r{rate:g}', *(('--composed',) if rate > 100 else ()),
                        duration=duration, control_rate=rate)
    finally:
        stop.set()
        hog.join(timeout=5)
    assert out.returncode == 0, out.stdout + out.stderr
    stamps = list(message_stamps(bag))
    ticks = [s for t, s in stamps if t == '/clock']
    assert len(ticks) == int(round(duration * rate)) + 1
    assert incomplete_ticks(stamps, tick_topics(list(graph_types()))) == []


def test_the_tick_check_fails_on_a_bag_with_a_lost_message(tmp_path):
    """The check above can fail: one leg state removed from a complete tick is found."""
    expected = tick_topics(list(graph_types()))
    tick = [(t, 50_000_000) for t, n in expected.items() for _ in range(n)]
    assert incomplete_ticks(tick, expected) == []
    tick.remove(('/legs/rm/state', 50_000_000))
    [gap] = incomplete_ticks(tick, expected)
    assert gap.stamp == 50_000_000 and gap.missing == {'/legs/rm/state': 1}


@pytest.mark.ros
@pytest.mark.realtime       # the intruder's node name comes with discovery, in wall time
def test_a_foreign_publisher_on_joint_commands_stops_the_run_and_is_named(tmp_path, ros_env,
                                                                          procs):
    config = _config(tmp_path, 'intruded', duration=60.0)
    bag = tmp_path / 'bag_intruded'
    run = procs.start('orchestrator', [*CLI, 'run', str(config), '--bag', str(bag)])
    deadline = time.monotonic() + 90
    while time.monotonic() < deadline and not list(bag.glob('*.mcap')):
        time.sleep(0.2)
    assert run.poll() is None, procs.log_text('orchestrator')
    time.sleep(1.0)
    procs.start('intruder', [sys.executable, '-c', '''
import rclpy, time
from sensor_msgs.msg import JointState
rclpy.init()
node = rclpy.create_node('intruder')
pub = node.create_publisher(JointState, '/joint_commands', 10)
end = time.monotonic() + 30
while time.monotonic() < end:
    pub.publish(JointState(name=['lf_tc'], position=[0.3]))
    time.sleep(0.05)
'''])
    assert run.wait(timeout=60) == 1
    log = procs.log_text('orchestrator')
    assert 'not alone on ROS_DOMAIN_ID' in log and '/intruder' in log, log
    assert 'failed: foreign publisher' in log


@pytest.mark.ros
def test_a_domain_held_by_another_run_is_refused(tmp_path):
    lock = DomainLock(use_env=False)
    domain = lock.domain
    lock.release()
    env = dict(os.environ, ROS_DOMAIN_ID=str(domain), ROS_AUTOMATIC_DISCOVERY_RANGE='LOCALHOST')
    holder = subprocess.Popen([sys.executable, '-c', f'''
from hexapod_bringup.session import DomainLock
import os, time
os.environ["ROS_DOMAIN_ID"] = "{domain}"
lock = DomainLock()
print("locked", flush=True)
time.sleep(60)
'''], stdout=subprocess.PIPE, text=True)
    try:
        assert holder.stdout.readline().strip() == 'locked'
        out, bag = _run(tmp_path, env, 'second')
        assert out.returncode == 2, out.stdout + out.stderr
        assert f'ROS_DOMAIN_ID={domain} is in use' in out.stderr
        assert str(holder.pid) in out.stderr
        assert not bag.exists()
    finally:
        holder.kill()
        holder.wait()


@pytest.mark.ros
def test_composed_and_multi_process_graphs_record_the_same_run(tmp_path, ros_env):
    runs = {}
    for mode, extra in (('multi', ()), ('composed', ('--composed',))):
        out, bag = _run(tmp_path, ros_env, mode, *extra, duration=2.0)
        assert out.returncode == 0, out.stdout + out.stderr
        topics = ['/joint_states', '/joint_commands', '/legs/lm/state']
        runs[mode] = decode_topics(bag, topics)
    for topic, msgs in runs['multi'].items():
        other = runs['composed'][topic]
        assert len(msgs) == len(other) > 40, topic
        if topic == '/joint_commands':      # six legs answer in any order within a tick
            key = (lambda m: (m[0], tuple(m[1].name)))
            msgs, other = sorted(msgs, key=key), sorted(other, key=key)
        for (t1, a), (t2, b) in zip(msgs, other):
            assert t1 == t2
            assert list(a.position) == list(b.position) if hasattr(a, 'position') else \
                list(a.joint_targets) == list(b.joint_targets)


RACE = '''
import sys, rclpy
from rclpy.node import Node
from std_msgs.msg import String
from hexapod_interface.ros_interface import run_node

class Racer(Node):
    def __init__(self):
        super().__init__('racer')
        self.pub = self.create_publisher(String, '/race', 10)
    def run(self, executor):
        if sys.argv[1] == 'shutdown':
            rclpy.shutdown()             # what the SIGINT handler does, between two bytecodes
        else:
            self.pub.destroy()           # a real error while the context is valid
        self.pub.publish(String(data='late'))

sys.exit(run_node(Racer, 'racer'))
'''


@pytest.mark.ros
def test_a_publish_racing_the_shutdown_is_a_clean_exit(ros_env):
    run = [sys.executable, '-c', RACE]
    ok = subprocess.run(run + ['shutdown'], env=ros_env, capture_output=True, text=True,
                        timeout=60)
    assert ok.returncode == 0, ok.stderr
    bad = subprocess.run(run + ['error'], env=ros_env, capture_output=True, text=True,
                         timeout=60)
    assert bad.returncode != 0 and 'Traceback' in bad.stderr
