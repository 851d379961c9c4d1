"""Runs one experiment: starts the recorder and the node graph, waits until it is connected,
runs it to the configured sim duration, watches every node, and stops everything cleanly.

A node that dies, or stops answering while the clock runs, ends the run: the rest is stopped,
the bag is closed (kept), the culprit is named and the run fails. Ctrl-C does the same.
"""
from __future__ import annotations

from contextlib import ExitStack
import copy
from dataclasses import dataclass, field
import os
from pathlib import Path
import resource
import signal
import subprocess
import sys
import threading
import time
from typing import Any, Dict, List, Optional

from hexapod_description.robot import LEGS
from hexapod_description.stamps import stamp_s
from hexapod_interface import topics
from hexapod_interface.topics import CLOCK, CMD_BODY_POSE, CMD_VEL, DIAGNOSTICS, graph_types
from hexapod_interface.topics import JOINT_STATES
from hexapod_interface.topics import qualified, relative
from hexapod_navigation.route import describe_route, FOLLOWER_STATUS, parse_route_record
from hexapod_recording.ticks import format_counts
import yaml

from hexapod_experiment.experiment import Experiment
from .graph import expected_endpoints, graph_commands, monitor_topics, ready_nodes
from .graph import expected_publishers, foreign_publishers, publisher_names, UNKNOWN_NODE
from .graph import namespace_args, recorder_command, recorder_parameters, resume_bridge
from .graph import graph_parameters, tick_topics, wait_for_graph
from .graph import driver_node, emulator_command, orchestrator_monitors
from .monitor import ChangeLog, RunMonitor, topic_owner
from .outcome import Evidence, problems, served, too_slow
from .process_group import ProcessGroup
from .sent import Sent
from .session import DomainLock, RosSession

DRIVER_STATUS = ('sim_bridge', 'dynamixel_driver')    # a driver's /diagnostics status name
PLANNER_STATUS = 'gait_planner'     # the planner's, with its body behaviours (tip-over guard)
# in the bag: every change of a parameter the graph's nodes accepted from the first node's
# start, each its ParameterEvent as the orchestrator heard it on /parameter_events (which is
# everyone's on the domain, outside a graph's namespace), or rebuilt from the node's log when
# the event was sent before the orchestrator's reader matched the node's writer
CHANGES_TOPIC = '/parameter_changes'
CHANGES_TYPE = 'rcl_interfaces/msg/ParameterEvent'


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
    problems: List[str] = field(default_factory=list)     # why it is not the configured run
    parameter_changes: List[str] = field(default_factory=list)   # accepted during the run
    halted: str = ''          # the planner's tip-over guard stopped the walk: its words
    sent: Dict[str, Any] = field(default_factory=dict)  # a driven run's commands (sent.Sent)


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


def add_changes_topic(recorder: Dict[str, Any]) -> None:
    """The recorder's parameters (graph.recorder_parameters) made to record CHANGES_TOPIC
    too, and to be ready only once it hears the orchestrator's publisher of it."""
    for key, entry in (('topic_types', f'{CHANGES_TOPIC}:{CHANGES_TYPE}'),
                       ('wait_for_publishers', f'{CHANGES_TOPIC}:1')):
        recorder[key] = [e for e in recorder.get(key, []) if e] + [entry]
    if recorder.get('topics'):
        recorder['topics'] = [*recorder['topics'], CHANGES_TOPIC]


def parameter_event(node: str, name: str, value: str) -> Any:
    """The ParameterEvent of one change as its node logged it (`value`: its repr)."""
    import ast
    from rcl_interfaces.msg import ParameterEvent
    from rclpy.parameter import Parameter
    try:
        param = Parameter(name, value=ast.literal_eval(value))
    except (ValueError, SyntaxError, TypeError):
        param = Parameter(name, value=value)
    return ParameterEvent(node=node, changed_parameters=[param.to_parameter_msg()])


class Interrupts:
    """SIGINT (Ctrl-C) during a run: the first raises KeyboardInterrupt (the run ends), any
    later one, and any once the run is ending, is only counted: the cleanup (every process
    stopped, the domain released, the bag closed) is never cut short. A Ctrl-C that came
    only while the run was ending is raised once it ended (the caller was interrupted). In
    the main thread only (elsewhere signals are not this thread's)."""

    def __init__(self) -> None:
        self.count = 0
        self.ending = False
        self._raised = False
        self._previous: Any = None

    def __enter__(self) -> 'Interrupts':
        if threading.current_thread() is threading.main_thread():
            self._previous = signal.signal(signal.SIGINT, self._handle)
        return self

    def __exit__(self, kind: Any, *exc: object) -> None:
        if self._previous is not None:
            signal.signal(signal.SIGINT, self._previous)
        if self.count and not self._raised and kind is None:
            raise KeyboardInterrupt

    def _handle(self, signum: int, frame: Any) -> None:
        self.count += 1
        if not (self.ending or self._raised):
            self._raised = True
            raise KeyboardInterrupt
        sys.stderr.write('interrupted again: still stopping the run\n')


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


class Run:
    """One experiment run, read top-down as its life:

        claim -> start -> wait_ready -> supervise -> stop -> check -> close

    claim: the bag's name and the ROS domain (+ namespace) are this run's, or it is refused
    before anything starts; start: the recorder, the emulator (an emulated robot), the graph
    (in processes of their own or composed in one) and the orchestrator's own listeners;
    wait_ready: every endpoint matched at both ends, every node announced, the graph alone on
    its topics, the bridge resumed; supervise: to the configured duration, failing on a
    node that dies, hangs or a foreign publisher; stop: the graph, then the recorder (after
    it took the last messages); check: the run was the configured one, whole (outcome.py:
    every tick in the bag, no timeout, stale or foreign command, reset, pause or parameter
    change), else it failed with what happened, and the summary says everything that
    happened, failure first (summary()); close: the session, the domain, a bag recovered if
    the recorder could not close it. `execute()` runs the whole life and returns the
    RunResult; the caller's Experiment is not changed.

    A failure at any step is a RunFailed naming the culprit; stop, check and close always
    run, each step of each whole even when one before it raised, and a Ctrl-C more never
    cuts them short (Interrupts).
    """

    def __init__(self, exp: Experiment, bag: Path, composed: bool = False,
                 hang_timeout: float = 10.0, startup_timeout: float = 90.0,
                 progress: bool = True, foxglove: Optional[int] = None,
                 wait_client: bool = False) -> None:
        self.exp = copy.deepcopy(exp)       # the emulator's links are filled in by claim()
        self.bag = Path(bag)
        self.composed = composed
        self.startup_timeout = startup_timeout
        self.foxglove = foxglove
        self.wait_client = wait_client      # the clock starts once a Foxglove client subscribed
        self.sim = self.exp.simulated
        self.driver = driver_node(self.exp.driver)
        self.result = RunResult(self.bag, False, '')
        self.progress = Progress(self.exp.duration, self.exp.name) if progress else None
        self.watch: Optional[RunMonitor] = None
        self.hang_timeout = hang_timeout
        self.logs: Optional[Path] = None
        self.lock: Optional[DomainLock] = None
        self.group: Optional[ProcessGroup] = None
        self.session: Optional[RosSession] = None
        self.barrier = False
        self._own: list = []
        self._publishers: Dict[str, int] = {}
        self._cpu_start: Dict[str, float] = {}
        self._cpu0 = 0.0
        self.driver_stats: Optional[Dict[str, str]] = None   # its last /diagnostics
        self.planner_stats: Dict[str, str] = {}              # the planner's, when it has any
        self.follower_stats: Dict[str, str] = {}     # the goal follower's last status
        self._cmd_vel: Any = None
        self.sent = Sent() if self.exp.driven else None    # what its users sent a driven run
        self.stopped_at: Optional[float] = None     # a driven run ended by Ctrl-C: sim time
        self._t_run = 0.0
        self.ran = ''                   # how long it ran, when it went to its end
        self.failures: List[str] = []   # why it failed, in the order they came
        self.changes = ChangeLog({qualified(self.exp.namespace, n)
                                  for n in graph_parameters(self.exp)},
                                 said=self.result.parameter_changes)
        self._events: Any = None                # their /parameter_events reader
        self._changes: Any = None               # the bag's publisher of them (CHANGES_TOPIC)
        self._unrecorded: list = []             # changes not yet sent to the recorder
        self._sent = 0                          # ParameterEvents sent to the recorder
        self._recorder_listens = False

    # -- the whole life ------------------------------------------------------------------

    def execute(self) -> RunResult:
        with Interrupts() as interrupts:
            try:
                self.claim()
                self.start()
                self.wait_ready()
                self.supervise()
            except RunFailed as e:
                self.failures.append(str(e))
                self.result.culprit = e.culprit
            except KeyboardInterrupt:
                if not self._driven_end():
                    self.failures.append('interrupted (Ctrl-C)')
                    self.result.culprit = 'user'
            finally:
                interrupts.ending = True
                self.end()
        return self.result

    def _driven_end(self) -> bool:
        """A driven run that was running ends on Ctrl-C as at its duration: ok if whole to
        where it got (check), the bag kept. False: not such a run."""
        watch = self.watch
        if not self.exp.driven or self.failures or watch is None or not watch.ticks or \
                not self._t_run:
            return False
        self.stopped_at = watch.sim_time
        result = self.result
        result.wall_time = time.monotonic() - self._t_run
        result.real_time_factor = self.stopped_at / result.wall_time if result.wall_time \
            else 0.0
        result.ok = True
        self.ran = (f'driven {self.stopped_at:.1f} s sim of {self.exp.duration:g} s, ended by '
                    f'Ctrl-C, in {result.wall_time:.1f} s wall')
        return True

    def end(self) -> None:
        """stop, check and close, each run whole even when one before it raised (its error
        is raised once all ran)."""
        if self.progress and self.group is not None and not self.result.ok:
            sys.stderr.write('\n')
        with ExitStack() as stack:
            stack.callback(self.close)
            stack.callback(self.check)
            stack.callback(self.stop)

    # -- claim -------------------------------------------------------------------------

    def claim(self) -> None:
        """The bag's name (claim_bag: BagTaken if another run has it) and a ROS domain
        (DomainLock: DomainInUse if the domain set is taken); the configs the nodes read,
        with the run's logs (nothing left in /tmp)."""
        self.logs = self.result.logs = claim_bag(self.bag)
        try:
            self.lock = DomainLock(namespace=self.exp.namespace)
        except BaseException:
            self.logs.rmdir()       # nothing was written: the name is free again
            raise
        exp = self.exp
        # where the run is, for a tool of one's own to attach to (README: attach to a run)
        where = dict(ros_domain_id=self.lock.domain, namespace=exp.namespace or '/',
                     discovery='localhost', orchestrator_pid=os.getpid(), bag=str(self.bag))
        (self.logs / 'run.yaml').write_text(yaml.safe_dump(where, sort_keys=False))
        if self.progress:
            print(f'{exp.name}: ROS_DOMAIN_ID={self.lock.domain}, namespace '
                  f'{exp.namespace or "/"} (attach: ROS_DOMAIN_ID={self.lock.domain} '
                  'ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST)', file=sys.stderr, flush=True)
        if exp.driven:      # said even without a progress bar: its user needs it
            print(f'{exp.name}: driven; in another terminal: scripts/hexapod teleop '
                  f'--domain {self.lock.domain}' + (f' --namespace {exp.namespace}'
                                                    if exp.namespace else '')
                  + '; Ctrl-C here ends the run', file=sys.stderr, flush=True)
        if not self.sim and exp.dynamixel.get('emulate'):
            exp.dynamixel.setdefault('port', str(self.logs / 'dxl'))
            exp.dynamixel.setdefault('sensor_port', str(self.logs / 'board'))
        self.config_file = self.logs / 'experiment.yaml'
        self.config_file.write_text(yaml.safe_dump(exp.to_dict(), sort_keys=False))
        types = graph_types(self.sim)
        if exp.driven:      # what its users send it is in its bag
            types.update({CMD_VEL: f'geometry_msgs/msg/{exp.driven}',
                          CMD_BODY_POSE: 'geometry_msgs/msg/PoseStamped'})
        self.recorded = exp.record_topics or list(types)
        self.recorder, self.barrier = recorder_parameters(
            exp, self.bag, {t: types[t] for t in self.recorded}, str(self.config_file),
            code_revision())
        add_changes_topic(self.recorder)

    # -- start -------------------------------------------------------------------------

    def start(self) -> None:
        """The orchestrator's node and listeners, then the processes: the recorder, the
        emulator (once its serial links exist) and the graph."""
        env = self.lock.env()
        env['ROS_LOG_DIR'] = str(self.logs / 'ros')
        self.group = ProcessGroup(self.logs, env)
        self.session = RosSession('orchestrator', self.lock.domain, self.exp.namespace)
        self.watch = RunMonitor(self.driver, ['gait_planner'] + [f'leg_{leg}' for leg in LEGS],
                                self.hang_timeout, lockstep=self.barrier)
        self._own = self._listen()
        self._t_start = time.monotonic()
        exp, group = self.exp, self.group
        if not self.composed:
            group.start('recorder', recorder_command(self.recorder, namespace=exp.namespace))
        if not self.sim and exp.dynamixel.get('emulate'):
            group.start('emulator', emulator_command(exp))
            from hexapod_dynamixel_emulator.links import wait_for_links
            if not wait_for_links([exp.dynamixel['port'], exp.dynamixel['sensor_port']],
                                  lambda: group.procs['emulator'].poll() is None):
                self._started_alive()
                raise RunFailed('the emulator made no serial links within its time; see '
                                f'{self.logs / "emulator.log"}', 'emulator')
        if self.composed:       # the recorder is one of the composed process's nodes
            rec_file = self.logs / 'recorder.yaml'
            rec_file.write_text(yaml.safe_dump(self.recorder))
            group.start('composed', [sys.executable, '-m', 'hexapod_bringup.composed',
                                     str(self.config_file), '--recorder', str(rec_file)])
        else:
            for name, argv in graph_commands(exp, monitors=orchestrator_monitors(self.barrier),
                                             recorder_barrier=self.barrier,
                                             recorded=self.recorded).items():
                group.start(name, argv)

    def _listen(self) -> list:
        """The orchestrator's listeners, feeding the watch; returned so that they are matched
        before the first tick. Lockstep: one message a tick (the recorder's acknowledgement)
        and /diagnostics; real time: also every node's output (graph.monitor_topics)."""
        from diagnostic_msgs.msg import DiagnosticArray
        from hexapod_interface.ros_interface import import_message, INTERFACE_QOS
        from hexapod_interface.ros_interface import RECORDED_TICK_TOPIC
        from std_msgs.msg import Header
        node, watch = self.session.node, self.watch

        def on_diagnostics(msg) -> None:
            for status in msg.status:
                values = {kv.key: kv.value for kv in status.values}
                if status.name in DRIVER_STATUS:
                    self.driver_stats = values
                elif status.name == FOLLOWER_STATUS:
                    self.follower_stats = values
                elif status.name == PLANNER_STATUS:
                    self.planner_stats = values
                    if 'halted_at' in values:
                        self.result.halted = status.message
                watch.diagnostics(status.name, values, time.monotonic())
        node.create_subscription(DiagnosticArray, relative(DIAGNOSTICS), on_diagnostics, 10)
        self._watch_changes()
        if self.barrier:
            return [node.create_subscription(
                Header, RECORDED_TICK_TOPIC,
                lambda m: watch.tick(stamp_s(m.stamp), time.monotonic()), INTERFACE_QOS)]
        own = []
        for topic in monitor_topics():
            owner = topic_owner(topic, self.driver)

            def on_message(m, owner=owner) -> None:
                if owner == self.driver:
                    watch.tick(stamp_s(m.header.stamp), time.monotonic())
                else:
                    watch.output(owner, time.monotonic())
            own.append(node.create_subscription(import_message(topics.types()[topic]),
                                                topics.relative(topic), on_message,
                                                INTERFACE_QOS))
        return own

    def _watch_changes(self) -> None:
        """What could change the run from outside its graph and is not a message it takes:
        a /cmd_vel publisher however brief (an experiment has none: DDS matches a reader
        with every writer before any message, best effort matches any), and every parameter
        change a node of the graph accepts from its start (/parameter_events, listened to
        before the first node starts; wait_ready catches up with what it missed)."""
        from geometry_msgs.msg import Twist
        from hexapod_interface.ros_interface import PublisherWatch
        from rcl_interfaces.msg import ParameterEvent
        # reliable, as deep as each node's history of them
        from rclpy.qos import qos_profile_parameter_events, qos_profile_sensor_data
        node = self.session.node
        if self.sent is not None:
            self._listen_driven()
        else:
            self._cmd_vel = PublisherWatch(0)
            node.create_subscription(Twist, relative(CMD_VEL), lambda m: None,
                                     qos_profile_sensor_data,
                                     event_callbacks=self._cmd_vel.callbacks())
        self._changes = node.create_publisher(ParameterEvent, relative(CHANGES_TOPIC),
                                              qos_profile_parameter_events)
        self._events = node.create_subscription(ParameterEvent, '/parameter_events',
                                                self._on_parameters,
                                                qos_profile_parameter_events)

    def _listen_driven(self) -> None:
        """A driven run's commands, each counted with its fields' ranges (self.sent)."""
        from geometry_msgs.msg import PoseStamped, Twist, TwistStamped
        from hexapod_gait_planner.posture import euler_zyx
        sent, node = self.sent, self.session.node

        def on_twist(m: Any) -> None:
            t = m.twist if isinstance(m, TwistStamped) else m
            sent.add(CMD_VEL, (t.linear.x, t.linear.y, t.angular.z))

        def on_pose(m: Any) -> None:
            q = m.pose.orientation
            try:
                angles = euler_zyx((q.w, q.x, q.y, q.z))
            except ValueError:
                angles = (float('nan'),) * 3
            sent.add(CMD_BODY_POSE, (m.pose.position.z, *angles))
        node.create_subscription(TwistStamped if self.exp.driven == 'TwistStamped' else Twist,
                                 relative(CMD_VEL), on_twist, 100)
        node.create_subscription(PoseStamped, relative(CMD_BODY_POSE), on_pose, 100)

    def _driven_publishers(self) -> None:
        """Who publishes a driven run's commands now (self.sent)."""
        found = publisher_names(self.session.node, [CMD_VEL, CMD_BODY_POSE])
        for topic, names in found.items():
            self.sent.saw(topic, [n for n in names if UNKNOWN_NODE not in n])

    def _on_parameters(self, msg: Any) -> None:
        """A /parameter_events message: the changes a node of the graph accepted, each with
        its value and sim time (or 'before the first tick'), for the summary and the bag."""
        from rclpy.parameter import parameter_value_to_python
        if msg.node not in self.changes.nodes or not (msg.changed_parameters or
                                                      msg.deleted_parameters):
            return
        when = f'at {self.watch.sim_time:.2f} s' if self.watch.ticks else \
            'before the first tick'
        for p in msg.changed_parameters:
            self.changes.heard(msg.node, p.name, repr(parameter_value_to_python(p.value)),
                               when)
        for p in msg.deleted_parameters:
            self.changes.heard(msg.node, p.name, None, when)
        self._record_changes([msg])

    def _catch_up_changes(self, when: str) -> None:
        """The changes only the nodes' logs have (their events were lost: sent before our
        reader matched their writers), said at `when` and recorded."""
        logs = [p.read_text(errors='replace') for p in sorted(self.logs.glob('*.log'))]
        self._record_changes([parameter_event(*change)
                              for change in self.changes.missed(logs, when)])

    def _record_changes(self, events: List[Any]) -> None:
        """Changes (ParameterEvents) into the bag, once the recorder listens (it matched our
        publisher before it said it was ready: graph.wait_for_graph)."""
        self._unrecorded += events
        if self._recorder_listens:
            for msg in self._unrecorded:
                self._changes.publish(msg)
            self._sent += len(self._unrecorded)
            self._unrecorded.clear()

    def _started_alive(self) -> None:
        """RunFailed naming the first process that died during the start-up."""
        dead = self.group.dead()
        if dead:
            name = dead[0]
            raise RunFailed(f'node {name} died during start-up (exit code '
                            f'{self.group.procs[name].returncode}); see '
                            f'{self.logs / (name + ".log")}', name)

    # -- wait ready ------------------------------------------------------------------------

    def wait_ready(self) -> None:
        """Every endpoint matched at both ends and every node announced (graph.wait_for_graph),
        the graph alone on its topics, the live view serving, the bridge resumed: then the
        clock starts."""
        exp, node, executor = self.exp, self.session.node, self.session.executor
        missing = wait_for_graph(node, executor,
                                 expected_endpoints(0, self.sim, self.recorded),
                                 self.startup_timeout, self._started_alive,
                                 ready=ready_nodes(exp) + [qualified(exp.namespace, 'recorder')],
                                 own=[(sub, 1) for sub in self._own] + [
                                     # every node's (and our own) events heard from now on
                                     (self._events, len(self.changes.nodes) + 1)])
        if missing:
            raise RunFailed('the graph did not connect within '
                            f'{self.startup_timeout:g} s: missing ' + '; '.join(missing[:5]),
                            'startup')
        self.session.spin_until(lambda: False, 0.1)     # the events delivered, taken
        self._catch_up_changes('before the first tick')
        self._recorder_listens = True
        self._record_changes([])
        self._publishers = expected_publishers(exp, self.barrier)
        self._check_alone()
        if self.foxglove is not None:
            self._start_foxglove()
        if self.sim:
            resume_bridge(node, executor)
        self.result.startup_time = time.monotonic() - self._t_start

    def _check_alone(self) -> None:
        """RunFailed if a topic the graph listens to or records has a foreign publisher."""
        def found() -> List[str]:
            return foreign_publishers(publisher_names(self.session.node, list(self._publishers)),
                                      self._publishers)
        foreign = found()
        if foreign and any(UNKNOWN_NODE in f for f in foreign):
            # a writer is discovered before its node's name (ros_discovery_info): wait for it
            self.session.spin_until(lambda: not any(UNKNOWN_NODE in f for f in found()), 3.0)
            foreign = found() or foreign
        if foreign:
            raise RunFailed(f'not alone on ROS_DOMAIN_ID {self.lock.domain}: '
                            + '; '.join(foreign), 'foreign publisher')

    def _start_foxglove(self, timeout: float = 30.0) -> None:
        """The live Foxglove view (hexapod_viewing.foxglove_view.live), once it serves: it
        writes its address to a file of the run's logs when it listens."""
        exp = self.exp
        ready = self.logs / 'foxglove.url'
        argv = [sys.executable, '-m', 'hexapod_viewing.foxglove_view', '--scene',
                exp.scene_spec(), '--port', str(self.foxglove), '--ready-file', str(ready),
                # ready once it hears every writer of the tick: the client sees the first
                '--wait-publishers', *format_counts(
                    {t: pubs for t, (pubs, _) in expected_endpoints(0, self.sim).items()
                     if pubs and t in topics.types()})]
        if self.wait_client:
            argv += ['--client-file', str(self.logs / 'foxglove.client')]
        if exp.namespace:
            argv += ['--ros-args', *namespace_args(exp.namespace)]
        self.group.start('foxglove', argv)
        if not self.session.spin_until(lambda: ready.exists() or self._started_alive(),
                                       timeout):
            raise RunFailed(f'the Foxglove server did not start within {timeout:g} s; see '
                            f'{self.logs / "foxglove.log"}', 'foxglove')
        print(f'foxglove: serving {ready.read_text().strip()}', file=sys.stderr, flush=True)
        if self.wait_client:
            client = self.logs / 'foxglove.client'
            print('foxglove: the run starts once a client subscribes (Ctrl-C to stop)',
                  file=sys.stderr, flush=True)
            self.session.spin_until(lambda: client.exists() or self._started_alive(), 1e9)

    # -- supervise -----------------------------------------------------------------------

    def supervise(self) -> None:
        """Spin until the driver ends on its own (the run is done); RunFailed when a node
        dies, hangs (RunMonitor's verdict) or a foreign publisher appears (checked every
        second)."""
        group, watch, executor = self.group, self.watch, self.session.executor
        self._cpu_start = group.cpu_seconds()
        self._cpu0 = sum(resource.getrusage(resource.RUSAGE_SELF)[:2])
        t_run = self._t_run = time.monotonic()
        watch.start(t_run)      # the hang watch counts from the first tick, not the launch
        if self.progress:
            self.progress.start = t_run   # and so does the bar's real-time factor
        bridge = 'composed' if self.composed else self.driver
        next_sample = 0.0
        while True:
            executor.spin_once(timeout_sec=0.05)
            if time.monotonic() >= next_sample:
                next_sample = time.monotonic() + 1.0
                self.result.peak_memory.update(group.peak_memory())
                self._check_alone()
                if self.sent is not None:
                    self._driven_publishers()
            if self.progress:
                self.progress.update(watch.sim_time)
            # the dead first, then the driver's code: a driver that ends on its own between
            # the two calls is then never reported as dead (it was, once in 400 runs)
            dead = group.dead()
            rc = group.poll(bridge)
            dead = [n for n in dead if n != bridge or rc != 0]
            if dead:
                name = dead[0]
                raise RunFailed(f'node {name} died at sim time {watch.sim_time:.2f} s (exit '
                                f'code {group.procs[name].returncode}); see '
                                f'{self.logs / (name + ".log")}', name)
            if rc == 0:
                self._await_closing_stats()
                break
            hung = watch.verdict(time.monotonic())
            if hung:
                raise RunFailed(hung[1], bridge if self.composed else hung[0])
        result, exp = self.result, self.exp
        result.wall_time = time.monotonic() - t_run
        result.real_time_factor = exp.duration / result.wall_time if result.wall_time else 0.0
        if self.progress:
            self.progress.update(watch.sim_time, force=True)
        result.ok = True
        self.ran = (f'{exp.duration:g} s sim in {result.wall_time:.1f} s wall (real-time '
                    f'factor {result.real_time_factor:.2f})')

    def _await_closing_stats(self, timeout: float = 10.0) -> None:
        """The driver ended its run: its closing /diagnostics (it waited until they were
        acknowledged) are in our reader's queue; take them (a driver whose statistics keep
        no sim time closes with the last ones). The wait ends when they are taken; its bound
        is long because on a loaded machine taking them took over 2 s (a whole run of a
        campaign was then reported cut short at its last periodic statistics)."""
        end = self.exp.duration - 0.5 / self.exp.control_rate

        def closing() -> bool:
            s = self.driver_stats
            return s is not None and ('sim_time' not in s or float(s['sim_time']) >= end)
        self.session.spin_until(closing, timeout)

    # -- stop --------------------------------------------------------------------------

    def stop(self) -> None:
        """Stop the graph, then the recorder (it drains what the stopped graph sent before it
        closes the bag), and complete the result: ticks, peak memory, CPU per process; a
        recorder that failed fails the run."""
        group, result, watch, exp = self.group, self.result, self.watch, self.exp
        if group is None:
            return
        with ExitStack() as stack:      # each step on its own, in the order read bottom-up
            stack.callback(self._stopped)
            stack.callback(group.stop, ['recorder'], timeout=10.0)
            stack.callback(group.stop, ['emulator'])
            stack.callback(group.stop, [n for n in group.procs
                                        if n not in ('recorder', 'emulator')])
            result.peak_memory.update(group.peak_memory())
            # a completed run had every tick; else from the stamps the watch saw (its
            # keep-last reader may skip some under load)
            if watch is not None and watch.ticks:
                whole = result.ok and self.stopped_at is None
                result.ticks = int(round((exp.duration if whole else watch.sim_time)
                                         * exp.control_rate)) + 1

    def _stopped(self) -> None:
        """What the stopped processes leave: a recorder that failed fails the run; the CPU
        time of each."""
        group, result = self.group, self.result
        if 'recorder' in group.procs and group.procs['recorder'].returncode not in (0, None):
            self.failures.append(f'recorder failed; see {self.logs / "recorder.log"}')
            if result.ok:
                result.ok, result.culprit = False, 'recorder'
        result.cpu_time = {n: t - self._cpu_start.get(n, 0.0)
                           for n, t in group.cpu_seconds().items()}
        result.cpu_time['orchestrator'] = \
            sum(resource.getrusage(resource.RUSAGE_SELF)[:2]) - self._cpu0

    # -- check -------------------------------------------------------------------------

    def check(self) -> None:
        """A run that went to its end is ok only if it was the configured run, whole
        (outcome.problems); then the summary (result.message) is made (summary())."""
        result = self.result
        if self.group is not None and self.logs is not None:
            self._catch_up_changes('before the first tick')
        if result.ok:
            result.problems += self._problems()
            if result.problems:
                result.ok, result.culprit = False, 'outcome'
                self.failures.append('not the configured run: ' + '; '.join(result.problems))
        result.message = self.summary()

    def _problems(self) -> List[str]:
        """What makes the run that went to its end not the configured one (outcome.problems,
        with the bag read back in lockstep)."""
        exp, duration, stats = self.exp, self.exp.duration, self.driver_stats
        if self.stopped_at is not None:     # Ctrl-C: whole to the driver's last statistics
            stats = stats or {}
            duration = float(stats.get('sim_time', self.stopped_at)) or self.stopped_at
        ev = Evidence(duration, exp.control_rate, stats,
                      parameter_changes=self.result.parameter_changes,
                      live_parameters=exp.live_parameters, planner_stats=self.planner_stats)
        if self._cmd_vel is not None and self._cmd_vel.foreign:
            ev.foreign = [f'{CMD_VEL}: {self._cmd_vel.total} publishers matched during the '
                          'run, the experiment has none']
        try:
            if exp.lockstep_sim:
                from hexapod_recording.bag import bag_info, message_stamps
                from hexapod_recording.ticks import incomplete_ticks
                counts = {t: v['count'] for t, v in bag_info(self.bag)['topics'].items()}
                clocked = next((t for t in (CLOCK, JOINT_STATES) if t in self.recorded), None)
                if clocked:
                    ev.bag_ticks = counts.get(clocked, 0)
                if self.barrier:
                    ev.incomplete_ticks = len(incomplete_ticks(
                        message_stamps(self.bag), tick_topics(self.recorded, self.sim)))
        except (OSError, ValueError, KeyError) as e:
            return [f'the bag cannot be read back: {e}'] + problems(ev)
        return problems(ev)

    def _unrecorded_changes(self) -> str:
        """' (n not in the bag)' when the bag has fewer of their ParameterEvents than were
        sent to it (or were to be)."""
        from hexapod_recording.bag import bag_info
        try:
            topics = bag_info(self.bag)['topics'] if self.bag.exists() else {}
        except (OSError, ValueError, KeyError):
            topics = {}
        n = self._sent + len(self._unrecorded) - topics.get(CHANGES_TOPIC, {}).get('count', 0)
        return f' ({n} not in the bag)' if n > 0 else ''

    def summary(self) -> str:
        """Everything that happened, in one line, failure first: why it failed (a machine
        that could not keep up with a real-time simulation named), how long it ran, the
        guard's halt, a live run's parameter changes (another's are its failure) and what
        its planner served."""
        result, exp = self.result, self.exp
        slow = too_slow(self.driver_stats, exp.control_rate) \
            if self.failures and self.sim and not exp.lockstep_sim else ''
        changes = f'{len(result.parameter_changes)} parameter changes' + \
            self._unrecorded_changes() + ': ' + '; '.join(result.parameter_changes) \
            if exp.live_parameters and result.parameter_changes else ''
        if self.sent is not None:
            result.sent = self.sent.as_dict()
        parts = [*self.failures, slow, self.ran, result.halted, changes,
                 served(self.planner_stats) if exp.live_parameters else '',
                 self.sent.describe(int(self.planner_stats.get('rejected_cmd_vel', 0)))
                 if self.sent is not None else '',
                 describe_route(parse_route_record(self.follower_stats.get('route', '[]')),
                                len(exp.route)) if exp.route else '']
        return f'{exp.name}: ' + '; '.join(p for p in parts if p)

    # -- close -------------------------------------------------------------------------

    def close(self) -> None:
        """The orchestrator's node, the domain, and the bag: one the recorder could not close
        (it was killed) is recovered from its intact part. Each is released on its own."""
        with ExitStack() as stack:      # in the order read bottom-up
            stack.callback(self._recover)
            if self.lock is not None:
                stack.callback(self.lock.release)
            if self.session is not None:
                stack.callback(self.session.close)

    def _recover(self) -> None:
        if self.group is not None and self.bag.exists() and \
                not (self.bag / 'metadata.yaml').exists():
            from hexapod_recording.bag import recover
            recover(self.bag)
            self.result.message += ' (bag recovered)'


def run_experiment(exp: Experiment, bag: Path, **kwargs: Any) -> RunResult:
    """Run one experiment into the bag directory `bag` (Run(exp, bag, **kwargs).execute())."""
    return Run(exp, bag, **kwargs).execute()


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


def run_to_new_bag(exp: Experiment, root: Path, **kwargs) -> RunResult:
    """run_experiment into a new bag under `root` named by default_bag_path; a name another
    run claimed meanwhile is passed over."""
    for attempt in range(1, 1000):
        try:
            return run_experiment(exp, default_bag_path(root, exp.name, attempt), **kwargs)
        except BagTaken:
            continue
    raise BagTaken(f'no free bag name under {root} for {exp.name}')
