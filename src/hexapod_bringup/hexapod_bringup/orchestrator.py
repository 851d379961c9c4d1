"""Runs one experiment: starts the recorder and the node graph, waits until it is connected,
runs it to the configured sim duration, watches every node, and stops everything cleanly.

A node that dies, or stops answering while the clock runs, ends the run: the rest is stopped,
the bag is closed (kept), the culprit is named and the run fails. Ctrl-C does the same.
"""
from __future__ import annotations

import copy
from dataclasses import dataclass, field
import os
from pathlib import Path
import resource
import subprocess
import sys
import time
from typing import Callable, Dict, Optional

from hexapod_description.robot import LEGS
from hexapod_description.stamps import stamp_s
from hexapod_interface import topics
from hexapod_interface.topics import qualified
import yaml

from hexapod_experiment.experiment import Experiment
from .graph import expected_endpoints, graph_commands, monitor_topics, ready_nodes
from .graph import expected_publishers, foreign_publishers, publisher_names
from .graph import namespace_args, recorder_command, recorder_parameters, resume_bridge
from .graph import wait_for_graph
from .monitor import RunMonitor
from .process_group import ProcessGroup
from .session import DomainLock, RosSession

RECORDED_TYPES = topics.types()         # every topic of the interface is recorded


class RunFailed(RuntimeError):
    def __init__(self, message: str, culprit: str = '') -> None:
        super().__init__(message)
        self.culprit = culprit


class BagTaken(FileExistsError):
    """The bag path is taken: the bag exists, or another run holds the name."""


def claim_bag(bag: Path) -> Path:
    """Claim `bag` for one run and return its log directory <bag>.logs, created exclusively
    (mkdir is atomic): of two runs given the same path, one claims it and the other gets
    BagTaken before it starts anything, so no run ever writes, recovers or deletes a bag
    another run holds."""
    bag = Path(bag)
    if bag.exists():
        raise BagTaken(f'bag exists already: {bag}')
    bag.parent.mkdir(parents=True, exist_ok=True)
    logs = bag.parent / f'{bag.name}.logs'
    try:
        logs.mkdir()
    except FileExistsError:
        raise BagTaken(f'bag {bag} is taken: {logs} exists (another run holds it, or held '
                       'it)') from None
    return logs


def new_directory(parent: Path, stem: str) -> Path:
    """parent/stem, or parent/stem_2, _3 ...: the first that this call creates (exclusive
    mkdir), so two runs started in the same second never share it."""
    Path(parent).mkdir(parents=True, exist_ok=True)
    for k in range(1, 10000):
        p = Path(parent) / (stem + (f'_{k}' if k > 1 else ''))
        try:
            p.mkdir()
            return p
        except FileExistsError:
            continue
    raise FileExistsError(f'no free directory name {stem}_<n> in {parent}')


@dataclass
class RunResult:
    bag: Path
    ok: bool
    message: str
    culprit: str = ''
    wall_time: float = 0.0
    startup_time: float = 0.0
    real_time_factor: float = 0.0
    logs: Path = field(default_factory=Path)
    peak_memory: Dict[str, int] = field(default_factory=dict)   # bytes per process
    cpu_time: Dict[str, float] = field(default_factory=dict)    # CPU s per process, from tick 0
    ticks: int = 0


def _watch(node, watch: RunMonitor, lockstep: bool) -> list:
    """The orchestrator's listeners, feeding `watch`; returned so that they are matched
    before the first tick. Lockstep: one message a tick (the recorder's acknowledgement) and
    /diagnostics; real time: also every node's output (graph.monitor_topics)."""
    from diagnostic_msgs.msg import DiagnosticArray
    from hexapod_interface.ros_interface import INTERFACE_QOS, RECORDED_TICK_TOPIC
    from hexapod_msgs.msg import LegState, LegTarget
    from sensor_msgs.msg import JointState
    from std_msgs.msg import Header

    def on_tick(stamp):
        watch.tick(stamp_s(stamp), time.monotonic())

    def on_diagnostics(msg):
        for status in msg.status:
            watch.diagnostics(status.name, {kv.key: kv.value for kv in status.values},
                              time.monotonic())
    node.create_subscription(DiagnosticArray, 'diagnostics', on_diagnostics, 10)
    if lockstep:
        return [node.create_subscription(Header, RECORDED_TICK_TOPIC,
                                         lambda m: on_tick(m.stamp), INTERFACE_QOS)]
    own = [node.create_subscription(JointState, 'joint_states',
                                    lambda m: on_tick(m.header.stamp), INTERFACE_QOS)]
    for leg in LEGS:
        own.append(node.create_subscription(
            LegState, f'legs/{leg}/state',
            lambda m, n=f'leg_{leg}': watch.output(n, time.monotonic()), INTERFACE_QOS))
        own.append(node.create_subscription(
            LegTarget, f'legs/{leg}/target',
            lambda m: watch.output('gait_planner', time.monotonic()), INTERFACE_QOS))
    ns = node.get_namespace().rstrip('/')
    assert sorted(s.topic_name for s in own) == sorted(qualified(ns, t) for t in monitor_topics())
    return own


def code_revision() -> str:
    root = Path(__file__).resolve()
    for p in [Path(os.environ.get('HEXAPOD_ROOT', '')), *root.parents]:
        if (p / '.git').exists():
            try:
                out = subprocess.run(['git', '-C', str(p), 'describe', '--always', '--dirty'],
                                     capture_output=True, text=True, timeout=10)
                return out.stdout.strip() or 'unknown'
            except (OSError, subprocess.SubprocessError):
                break
    return 'unknown'


class Progress:
    """One line of sim time and real-time factor; a line every 5 s when not on a terminal."""

    def __init__(self, total: float, label: str) -> None:
        self.total, self.label = total, label
        self.tty = sys.stderr.isatty()
        self._last = 0.0
        self.start = time.monotonic()

    def update(self, sim: float, force: bool = False) -> None:
        now = time.monotonic()
        if not force and now - self._last < (0.2 if self.tty else 5.0):
            return
        self._last = now
        wall = now - self.start
        rtf = sim / wall if wall > 0 else 0.0
        frac = min(sim / self.total, 1.0) if self.total else 1.0
        bar = '#' * int(30 * frac) + '-' * (30 - int(30 * frac))
        line = (f'{self.label} [{bar}] {sim:6.1f}/{self.total:.0f} s sim, '
                f'real-time factor {rtf:5.2f}')
        if self.tty:
            sys.stderr.write('\r' + line)
            if force:
                sys.stderr.write('\n')
        else:
            sys.stderr.write(line + '\n')
        sys.stderr.flush()


def run_experiment(exp: Experiment, bag: Path, composed: bool = False,
                   hang_timeout: float = 10.0, startup_timeout: float = 90.0,
                   progress: bool = True, foxglove: Optional[int] = None) -> RunResult:
    """Run one experiment into the bag directory `bag` (claimed first: claim_bag): start the
    recorder and the graph, wait until it is connected and alone, supervise it to the end
    (_supervise), stop it (_teardown). The caller's `exp` is not changed."""
    exp = copy.deepcopy(exp)        # the emulator's links are filled in below
    bag = Path(bag)
    logs = claim_bag(bag)
    lock = DomainLock(namespace=exp.namespace)
    env = lock.env()
    env['ROS_LOG_DIR'] = str(logs / 'ros')
    sim = exp.driver == 'sim'
    if not sim and exp.dynamixel.get('emulate'):
        exp.dynamixel.setdefault('port', str(logs / 'dxl'))
        exp.dynamixel.setdefault('sensor_port', str(logs / 'board'))
    # the configs the nodes read live with the run's logs (nothing left in /tmp)
    cfg = logs / 'experiment.yaml'
    cfg.write_text(yaml.safe_dump(exp.to_dict(), sort_keys=False))
    topics = exp.record_topics or list(RECORDED_TYPES)
    expected = expected_endpoints(1, sim)
    recorder, barrier = recorder_parameters(
        exp, bag, {t: RECORDED_TYPES[t] for t in topics if t in RECORDED_TYPES}, str(cfg),
        code_revision())
    rec_file = logs / 'recorder.yaml'
    if composed:     # the recorder is one of the composed process's nodes
        rec_file.write_text(yaml.safe_dump(recorder))
    group = ProcessGroup(logs, env)
    session = RosSession('orchestrator', lock.domain, exp.namespace)
    node, executor = session.node, session.executor
    bridge = 'composed' if composed else ('sim_bridge' if sim else 'driver')
    watch = RunMonitor('sim_bridge' if sim else 'driver',
                       ['gait_planner'] + [f'leg_{leg}' for leg in LEGS], hang_timeout,
                       lockstep=barrier)
    own = _watch(node, watch, barrier)
    monitors = 0 if barrier else 1
    t_start = time.monotonic()
    cpu_start: Dict[str, float] = {}
    cpu0 = 0.0
    result = RunResult(bag, False, '', logs=logs)
    bar = Progress(exp.duration, exp.name) if progress else None
    try:
        _start_processes(group, exp, composed, recorder, cfg, rec_file, monitors, barrier)
        alive = _startup_watch(group, logs)
        missing = wait_for_graph(node, executor, expected, startup_timeout, alive,
                                 ready=ready_nodes(exp) + [qualified(exp.namespace, 'recorder')],
                                 own=[(sub, 1) for sub in own])
        if missing:
            raise RunFailed('the graph did not connect within '
                            f'{startup_timeout:g} s: missing ' + '; '.join(missing[:5]),
                            'startup')
        publishers = expected_publishers(exp, barrier)

        def alone() -> None:
            foreign = foreign_publishers(publisher_names(node, list(publishers)), publishers)
            if foreign:
                raise RunFailed(f'not alone on ROS_DOMAIN_ID {lock.domain}: '
                                + '; '.join(foreign), 'foreign publisher')
        alone()
        if foxglove is not None:
            _start_foxglove(group, exp, foxglove, alive)
        if sim:
            resume_bridge(node, executor)
        result.startup_time = time.monotonic() - t_start
        cpu_start = group.cpu_seconds()
        cpu0 = sum(resource.getrusage(resource.RUSAGE_SELF)[:2])
        t_run = time.monotonic()
        watch.start(t_run)      # the hang watch counts from the first tick, not the launch
        if bar:
            bar.start = t_run   # and so does the bar's real-time factor
        _supervise(group, executor, watch, bar, result, alone, bridge, composed, logs)
        result.wall_time = time.monotonic() - t_run
        result.real_time_factor = exp.duration / result.wall_time if result.wall_time else 0.0
        if bar:
            bar.update(watch.sim_time, force=True)
        result.ok, result.message = True, f'{exp.name}: {exp.duration:g} s sim in ' \
            f'{result.wall_time:.1f} s wall (real-time factor {result.real_time_factor:.2f})'
    except RunFailed as e:
        result.message, result.culprit = str(e), e.culprit
    except KeyboardInterrupt:
        result.message, result.culprit = 'interrupted (Ctrl-C)', 'user'
    finally:
        if bar and not result.ok:
            sys.stderr.write('\n')
        _teardown(group, executor, watch, barrier, result, exp, cpu_start, cpu0, logs)
        session.close()
        lock.release()
    if not (bag / 'metadata.yaml').exists() and bag.exists():
        from hexapod_recording.bag import recover
        recover(bag)
        result.message += ' (bag recovered)'
    return result


def _start_processes(group: ProcessGroup, exp: Experiment, composed: bool,
                     recorder: Dict[str, object], cfg: Path, rec_file: Path, monitors: int,
                     barrier: bool) -> None:
    """The recorder, the emulator (an emulated robot: once its serial links exist) and the
    graph, in processes of their own or composed in one."""
    if not composed:
        group.start('recorder', recorder_command(recorder, namespace=exp.namespace))
    if exp.driver != 'sim' and exp.dynamixel.get('emulate'):
        group.start('emulator', [sys.executable, '-m', 'hexapod_dynamixel.emulator',
                                 '--servo-link', exp.dynamixel['port'], '--sensor-link',
                                 exp.dynamixel['sensor_port'], '--scene', exp.scene_spec()])
        from hexapod_dynamixel.emulator import wait_for_links
        wait_for_links([exp.dynamixel['port'], exp.dynamixel['sensor_port']],
                       lambda: group.procs['emulator'].poll() is None)
    if composed:
        group.start('composed', [sys.executable, '-m', 'hexapod_bringup.composed', str(cfg),
                                 '--recorder', str(rec_file)])
    else:
        for name, argv in graph_commands(exp, extra_subscribers=1, monitors=monitors,
                                         recorder_barrier=barrier).items():
            group.start(name, argv)


def _startup_watch(group: ProcessGroup, logs: Path) -> Callable[[], None]:
    """A check for the start-up: RunFailed naming the first process that died."""
    def alive() -> None:
        dead = group.dead()
        if dead:
            name = dead[0]
            raise RunFailed(f'node {name} died during start-up (exit code '
                            f'{group.procs[name].returncode}); see {logs / (name + ".log")}',
                            name)
    return alive


def _supervise(group: ProcessGroup, executor, watch: RunMonitor, bar, result: RunResult,
               alone: Callable[[], None], bridge: str, composed: bool, logs: Path) -> None:
    """Spin until the driver ends on its own (the run is done); RunFailed when a node dies,
    hangs (RunMonitor's verdict) or a foreign publisher appears (checked every second)."""
    next_sample = 0.0
    while True:
        executor.spin_once(timeout_sec=0.05)
        if time.monotonic() >= next_sample:
            next_sample = time.monotonic() + 1.0
            result.peak_memory.update(group.peak_memory())
            alone()
        if bar:
            bar.update(watch.sim_time)
        # the dead first, then the driver's code: a driver that ends on its own between the
        # two calls is then never reported as dead (it was, once in 400 runs)
        dead = group.dead()
        rc = group.poll(bridge)
        dead = [n for n in dead if n != bridge or rc != 0]
        if dead:
            name = dead[0]
            raise RunFailed(f'node {name} died at sim time {watch.sim_time:.2f} s (exit code '
                            f'{group.procs[name].returncode}); see {logs / (name + ".log")}',
                            name)
        if rc == 0:
            return
        hung = watch.verdict(time.monotonic())
        if hung:
            raise RunFailed(hung[1], bridge if composed else hung[0])


def _teardown(group: ProcessGroup, executor, watch: RunMonitor, barrier: bool,
              result: RunResult, exp: Experiment, cpu_start: Dict[str, float], cpu0: float,
              logs: Path) -> None:
    """Stop the graph, then the recorder (after it took the last messages), and complete the
    result: ticks, peak memory, CPU per process; a recorder that failed fails the run."""
    result.peak_memory.update(group.peak_memory())
    # a completed run had every tick; else from the stamps the watch saw (its keep-last
    # reader may skip some under load)
    result.ticks = int(round((exp.duration if result.ok else watch.sim_time)
                             * exp.control_rate)) + 1 if watch.ticks else 0
    others = [n for n in group.procs if n not in ('recorder', 'emulator')]
    group.stop(others)
    group.stop(['emulator'])
    if not barrier:
        # let the recorder take the last messages (in the tick barrier it has them all)
        end = time.monotonic() + 0.5
        while time.monotonic() < end:
            executor.spin_once(timeout_sec=0.05)
    group.stop(['recorder'], timeout=10.0)
    if 'recorder' in group.procs and group.procs['recorder'].returncode not in (0, None) \
            and result.ok:
        result.ok = False
        result.message = f'recorder failed; see {logs / "recorder.log"}'
        result.culprit = 'recorder'
    result.cpu_time = {n: t - cpu_start.get(n, 0.0) for n, t in group.cpu_seconds().items()}
    result.cpu_time['orchestrator'] = sum(resource.getrusage(resource.RUSAGE_SELF)[:2]) - cpu0


def default_bag_path(root: Path, name: str, attempt: int = 1) -> Path:
    """<root>/<local time>_<name>, with _<n> from the second free candidate on; a run claims
    it (claim_bag), and on BagTaken the caller tries the next attempt."""
    stamp = time.strftime('%Y%m%d-%H%M%S')
    k = attempt
    while True:
        p = Path(root) / (f'{stamp}_{name}' + (f'_{k}' if k > 1 else ''))
        if not p.exists() and not p.with_name(p.name + '.logs').exists():
            return p
        k += 1


def _start_foxglove(group: ProcessGroup, exp: Experiment, port: int,
                    alive: Callable[[], None], timeout: float = 30.0) -> None:
    """The live Foxglove view (foxglove_view.live), once it serves."""
    argv = [sys.executable, '-m', 'hexapod_viewing.foxglove_view', '--scene', exp.scene_spec(),
            '--port', str(port)]
    if exp.bridge.get('robot_file'):
        argv += ['--robot-file', exp.bridge['robot_file']]
    if exp.namespace:
        argv += ['--ros-args', *namespace_args(exp.namespace)]
    group.start('foxglove', argv)
    deadline = time.monotonic() + timeout
    while 'serving ws://' not in group.log_text('foxglove'):
        alive()
        if time.monotonic() > deadline:
            raise RunFailed(f'the Foxglove server did not start within {timeout:g} s',
                            'foxglove')
        time.sleep(0.05)
    line = next(x for x in group.log_text('foxglove').splitlines() if 'serving ws://' in x)
    print(line, file=sys.stderr, flush=True)


def run_to_new_bag(exp: Experiment, root: Path, **kwargs) -> RunResult:
    """run_experiment into a new bag under `root` named by default_bag_path; a name another
    run claimed meanwhile is passed over."""
    for attempt in range(1, 1000):
        try:
            return run_experiment(exp, default_bag_path(root, exp.name, attempt), **kwargs)
        except BagTaken:
            continue
    raise BagTaken(f'no free bag name under {root} for {exp.name}')
