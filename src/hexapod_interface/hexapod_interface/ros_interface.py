"""What the project's nodes share on the ROS side: the QoS of the robot interface and
planner/leg topics, parameter declaration with ParameterDescriptor (description, range,
read_only), the finiteness check of their set-parameters callbacks, and the start-up gate
that tells a lockstep run when every endpoint is matched (ReadinessGate, /graph/ready).

The rest of hexapod_description never imports ROS; this module does (rclpy, rcl_interfaces
and, inside the functions that need them, the message packages).
"""
from __future__ import annotations

import importlib
import math
from typing import Any, Callable, Iterable, Optional, Sequence, Tuple

from rcl_interfaces.msg import FloatingPointRange, ParameterDescriptor, SetParametersResult
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

from hexapod_description.parameters import Param
from .topics import BODY_POSE, DIAGNOSTICS, IMU, JOINT_STATES, READY, RECORDED_TICK
from .topics import relative, wrench_topic

# Sensor, command, target and state topics: reliable, keep last 10 (lockstep loses nothing).
INTERFACE_QOS = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE,
                           history=HistoryPolicy.KEEP_LAST, durability=DurabilityPolicy.VOLATILE)
# A driver's /joint_commands reader: one message per leg per tick from six writers share one
# keep-last history (the topic has no key), so it holds 20 ticks of them: a driver busy with a
# slow tick (physics, a bus transfer) loses none. Depth is not part of QoS matching.
COMMAND_READER_QOS = QoSProfile(depth=120, reliability=ReliabilityPolicy.RELIABLE,
                                history=HistoryPolicy.KEEP_LAST,
                                durability=DurabilityPolicy.VOLATILE)

# A latched topic (topics.latched(): the robot description, the static transforms): the last
# message is kept for subscribers that join later (tf2's StaticBroadcasterQoS).
LATCHED_QOS = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                         history=HistoryPolicy.KEEP_LAST,
                         durability=DurabilityPolicy.TRANSIENT_LOCAL)


def topic_qos(topic: str) -> QoSProfile:
    """The QoS a publisher of an interface topic offers (LATCHED_QOS or INTERFACE_QOS)."""
    from .topics import latched
    return LATCHED_QOS if topic in latched() else INTERFACE_QOS


# Start-up announcements (topics.READY): latched, so a listener that matches late still hears
# every node that is ready.
READY_QOS = LATCHED_QOS
# a listener's history: the topic has no key, so every node's announcement shares it
READY_LISTEN_QOS = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE,
                              history=HistoryPolicy.KEEP_LAST,
                              durability=DurabilityPolicy.TRANSIENT_LOCAL)

# topics.READY and topics.RECORDED_TICK as a node creates them (relative: in the graph's
# namespace), still importable from here for the orchestrator, the bridge node and
# tests/test_readiness.py
READY_TOPIC = relative(READY)
RECORDED_TICK_TOPIC = relative(RECORDED_TICK)

# (publisher or subscription, matched peers it needs); None: the endpoint does not exist yet
Endpoints = Sequence[Tuple[Any, int]]


def declare(node: Any, name: str, default: Any, description: str,
            value_range: Optional[Tuple[float, float]] = None, read_only: bool = False) -> Any:
    """Declare a parameter with its descriptor and return its (possibly overridden) value."""
    return declare_param(node, Param(name, default, description, value_range,
                                     read_only=read_only))


def declare_param(node: Any, param: Param) -> Any:
    """Declare `param` (hexapod_description.parameters) with its descriptor (description,
    range, read-only) and return its value, checked by the Param: rclpy checks the range but
    lets NaN through and knows no choices; a bad value raises ValueError naming it."""
    d = ParameterDescriptor(description=param.description, read_only=param.read_only)
    if param.range is not None and isinstance(param.default, float):
        d.floating_point_range = [FloatingPointRange(from_value=float(param.range[0]),
                                                     to_value=float(param.range[1]))]
    if param.choices:
        d.additional_constraints = f'one of {", ".join(param.choices)}'
    value = node.declare_parameter(param.name, param.default, d).value
    try:
        return param.check(value)
    except ValueError as e:
        raise ValueError(f'parameter {e}') from None


LOCK_PARAMETERS = Param('lock_parameters', False, 'refuse every change of a parameter once '
                        'it is declared: an experiment\'s run, whose result depends on them '
                        '(hexapod run sets it unless the experiment has live_parameters: '
                        'true)', read_only=True)


def guard_parameters(node: Any) -> None:
    """Every node's parameter guard: with lock_parameters, a change of a declared parameter
    is refused with the reason (declaring one is not a change); every accepted change is
    logged (who changed what is not known to a node; that a value changed must at least be
    on record, in /rosout, and on /parameter_events as ROS publishes it)."""
    if declare_param(node, LOCK_PARAMETERS):
        def refuse(params: Iterable[Any]) -> SetParametersResult:
            changed = [p.name for p in params if node.has_parameter(p.name)]
            if changed:
                return SetParametersResult(successful=False, reason=(
                    f'{", ".join(changed)}: parameters are locked for this run '
                    '(lock_parameters: the experiment\'s result depends on them)'))
            return SetParametersResult(successful=True)
        node.add_on_set_parameters_callback(refuse)
    node.add_post_set_parameters_callback(lambda params: node.get_logger().warning(
        'parameters changed: ' + ', '.join(f'{p.name}={p.value!r}' for p in params)))


class PublisherWatch:
    """The publishers a subscription matched over its life, against the number the graph has
    on that topic (`expected`; None: any number is fine).

    DDS matches a reader with a writer before it delivers the writer's first message, so a
    publisher however brief is seen here first: `intruded` is true while more publishers are
    matched than the graph has (a message taken then may be foreign: the node refuses it),
    `foreign` counts the publishers beyond the graph's over the whole life. Pass
    `callbacks()` as the subscription's event_callbacks. (rclpy's message info carries no
    publisher GID, so a message cannot be told apart by its sender.)"""

    def __init__(self, expected: Optional[int]) -> None:
        self.expected = expected
        self.total = self.current = 0

    def callbacks(self) -> Any:
        from rclpy.event_handler import SubscriptionEventCallbacks
        return SubscriptionEventCallbacks(matched=self._on_matched)

    def _on_matched(self, info: Any) -> None:
        self.total, self.current = info.total_count, info.current_count

    @property
    def intruded(self) -> bool:
        return self.expected is not None and self.current > self.expected

    @property
    def foreign(self) -> int:
        return 0 if self.expected is None else max(0, self.total - self.expected)


def reject_non_finite(params: Iterable[Any]) -> SetParametersResult:
    """Set-parameters check: refuse NaN/inf doubles (the ranges are rclpy's job)."""
    for p in params:
        v = p.value
        if isinstance(v, float) and not math.isfinite(v):
            return SetParametersResult(successful=False, reason=f'{p.name} must be finite')
    return SetParametersResult(successful=True)


def matched(endpoints: Endpoints) -> bool:
    """True when every endpoint is matched from this side: a publisher with at least n matched
    subscriptions, a subscription with at least n matched publishers.

    DDS matches the two ends of a pair independently: a publisher that sees a subscription
    may still send into a reader that has not matched it yet, and a volatile sample sent then
    is lost. So a node that starts a lockstep run checks its own ends of every pair, and each
    node its own (ReadinessGate).
    """
    for endpoint, n in endpoints:
        if endpoint is None:
            return False
        count = (endpoint.get_subscription_count() if hasattr(endpoint, 'get_subscription_count')
                 else endpoint.get_publisher_count())
        if count < n:
            return False
    return True


class ReadinessGate:
    """Start-up of a node in a lockstep graph, in two stages, checked every `period` s:

    1. once the `first()` endpoints are matched (see matched()), `then()` is called: the node
       subscribes the tick topic (/joint_states), which a lockstep driver counts before its
       first tick; then() returns the endpoints it created;
    2. once those are matched too, the node's fully qualified name is published on
       topics.READY (latched), and again every `repeat` s: a late-joining reader does not
       always get the latched sample from Fast DDS (eProsima/Fast-DDS#3822). An orchestrator
       resumes the driver only when every node said so (hexapod_bringup.graph.wait_for_graph).
    """

    def __init__(self, node: Any, first: Callable[[], Endpoints],
                 then: Callable[[], Endpoints] = tuple, period: float = 0.05,
                 repeat: float = 1.0) -> None:
        from rclpy.clock import Clock, ClockType
        from std_msgs.msg import String
        self._node, self._first, self._then = node, first, then
        self._second: Optional[Endpoints] = None
        self.ready = False
        self._pub = node.create_publisher(String, relative(READY), READY_QOS)
        self._msg = String(data=node.get_fully_qualified_name())
        self._clock = Clock(clock_type=ClockType.STEADY_TIME)
        self._repeat = repeat
        self._timer = node.create_timer(period, self.check, clock=self._clock)
        self.check()

    def check(self) -> None:
        if self.ready:
            return
        if self._second is None:
            if not matched(self._first()):
                return
            self._second = tuple(self._then())
        if matched(self._second):
            self.ready = True
            self._timer.cancel()
            self._node.destroy_timer(self._timer)
            self._timer = self._node.create_timer(self._repeat, self._announce,
                                                  clock=self._clock)
            self._announce()
            self._node.get_logger().info('every endpoint matched: ready')

    def _announce(self) -> None:
        self._pub.publish(self._msg)


def wait_for_acks(node: Any, timeout: float = 1.0) -> bool:
    """Before a node that published reliably ends on its own (a driver at max time, a
    replay): wait, at most `timeout` s in all, until every matched subscription acknowledged
    what the node's publishers sent; the last messages could otherwise go with the process.
    False if some were still unacknowledged (e.g. a subscriber that died)."""
    import time
    from rclpy.duration import Duration
    end = time.monotonic() + timeout
    ok = True
    for pub in node.publishers:
        left = max(end - time.monotonic(), 0.0)
        ok = pub.wait_for_all_acked(Duration(nanoseconds=int(left * 1e9))) and ok
    return ok


def finish_node(node: Any) -> None:
    """Last words of a node before destroy_node(): a driver's close() (torque off, ports) and
    a bridge's log_stats(), where it has them."""
    for final in ('close', 'log_stats'):
        if hasattr(node, final):
            getattr(node, final)()


PARENT_ENV = 'HEXAPOD_PARENT_PID'


def die_with_parent(parent: Optional[int] = None, sig: int = 15) -> None:
    """Ask Linux to send this process `sig` (SIGTERM: a node shuts down cleanly, a recorder
    closes its bag) when its parent dies (prctl PR_SET_PDEATHSIG), so that nothing a killed
    orchestrator started runs on. `parent`: the pid expected as parent (default: the
    HEXAPOD_PARENT_PID that ProcessGroup sets; neither: nothing to do). If that parent is
    already gone, the signal is sent at once. Elsewhere than Linux: nothing."""
    import ctypes
    import os
    import signal
    import sys
    if parent is None:
        parent = int(os.environ.get(PARENT_ENV, '0') or 0)
    if not parent or not sys.platform.startswith('linux'):
        return
    libc = ctypes.CDLL(None, use_errno=True)
    if libc.prctl(1, int(sig), 0, 0, 0) != 0:       # 1: PR_SET_PDEATHSIG
        return
    if os.getppid() != parent:                       # it died before the prctl
        signal.raise_signal(int(sig))


EXECUTORS = ('events', 'single')


FASTDDS_PROFILES = 'FASTRTPS_DEFAULT_PROFILES_FILE'    # Fast DDS 2.14 reads this variable


def fastdds_profiles() -> str:
    """The project's Fast DDS profiles (config/fastdds_profiles.xml: quick discovery and
    acknowledgements, its comment says why and what it costs); '' if not installed."""
    from pathlib import Path
    try:
        from ament_index_python.packages import get_package_share_directory
        path = Path(get_package_share_directory('hexapod_interface')) / 'config' / \
            'fastdds_profiles.xml'
    except (ImportError, LookupError):
        return ''
    return str(path) if path.is_file() else ''


def local_discovery(env: Any) -> Any:
    """The project's discovery defaults set in `env` (os.environ before a process's first
    participant, or a child's environment), each unless the caller chose: on this machine
    only (ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST) and the Fast DDS profiles."""
    env.setdefault('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
    if FASTDDS_PROFILES not in env:         # (the package index is looked up only then)
        profiles = fastdds_profiles()
        if profiles:
            env[FASTDDS_PROFILES] = profiles
    return env


def make_executor(context: Any = None) -> Any:
    """The executor every node and tool of the project spins: rclpy's EventsExecutor
    (rclpy.experimental; its callbacks are dispatched from C++, about 6x less overhead per
    message than the SingleThreadedExecutor, which rebuilds its wait set on every spin), or
    the SingleThreadedExecutor when HEXAPOD_EXECUTOR=single (to compare, see
    benchmarks/bench_profile.py)."""
    import os
    kind = os.environ.get('HEXAPOD_EXECUTOR', 'events')
    if kind not in EXECUTORS:
        raise ValueError(f'HEXAPOD_EXECUTOR must be one of {EXECUTORS}, got {kind!r}')
    if kind == 'single':
        from rclpy.executors import SingleThreadedExecutor
        return SingleThreadedExecutor(context=context)
    # what rclpy.experimental.EventsExecutor() does, except that its faulthandler.enable()
    # needs a stderr with a file descriptor (pytest's captured stderr has none)
    import faulthandler
    import rclpy
    from rclpy.impl.implementation_singleton import rclpy_implementation
    context = context or rclpy.get_default_context()
    try:
        faulthandler.enable()
    except (AttributeError, ValueError, OSError):
        pass
    executor = rclpy_implementation.EventsExecutor(context)
    context.on_shutdown(executor.wake)
    return executor


def spin(executor: Any, context: Any = None) -> None:
    """Spin until the context shuts down. A loop of spin_once(timeout) rather than
    executor.spin(): the Jazzy wheel's EventsExecutor.spin() busy-waits (one core at 100 %
    while idle) and does not return on shutdown; spin_once sleeps and raises
    ExternalShutdownException when the context ends."""
    import rclpy
    from rclpy.executors import ExternalShutdownException
    try:
        while rclpy.ok(context=context):
            executor.spin_once(timeout_sec=0.1)
    except ExternalShutdownException:
        pass


def run_node(factory: Callable[[], Any], label: str, args: Optional[list] = None) -> int:
    """The main() of a node, as in ros2/demos: init, spin (or the node's own run(executor)
    loop, for drivers that pace themselves), and on Ctrl-C or external shutdown
    finish_node(), destroy_node() and try_shutdown(). A ValueError or FileNotFoundError from
    the constructor (invalid parameters) prints '<label>: error: ...' and returns 2.

    Ctrl-C / SIGTERM shut the context down from Python's signal handler, which runs between
    two bytecodes of the main thread: a node busy in its own loop (publishing a tick) then
    gets an RCLError from a publisher whose context just ended. That is the shutdown, not a
    failure; the same error while the context is valid is raised."""
    import rclpy
    from rclpy.executors import ExternalShutdownException
    from rclpy.impl.implementation_singleton import rclpy_implementation
    rclpy.init(args=args)
    die_with_parent()
    node = None
    code = 0
    try:
        node = factory()
        executor = make_executor()
        executor.add_node(node)
        if hasattr(node, 'run'):
            node.run(executor)
        else:
            spin(executor)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except rclpy_implementation.RCLError:
        if rclpy.ok():
            raise
    except (ValueError, FileNotFoundError) as e:
        print(f'{label}: error: {e}', flush=True)
        code = 2
    finally:
        if node is not None:
            finish_node(node)
            node.destroy_node()
        rclpy.try_shutdown()
    return code


class InterfacePublishers:
    """The driver side of the robot interface (docs/robot_interface.md): its publishers on a
    node, and the packing of one tick's arrays into its messages, frames included. Shared by
    every driver (the sim bridge, the Dynamixel driver) so that they publish alike."""

    def __init__(self, node: Any, legs: Sequence[str], joint_names: Sequence[str]) -> None:
        from diagnostic_msgs.msg import DiagnosticArray
        from geometry_msgs.msg import PoseStamped, WrenchStamped
        from sensor_msgs.msg import Imu, JointState
        self._types = dict(joint_state=JointState, wrench=WrenchStamped, imu=Imu)
        self.legs, self.joint_names = tuple(legs), list(joint_names)
        q = INTERFACE_QOS
        self.joint_states = node.create_publisher(JointState, relative(JOINT_STATES), q)
        self.wrench = {leg: node.create_publisher(WrenchStamped, relative(wrench_topic(leg)), q)
                       for leg in self.legs}
        self.imu = node.create_publisher(Imu, relative(IMU), q)
        self.pose = node.create_publisher(PoseStamped, relative(BODY_POSE), q)
        self.diagnostics = node.create_publisher(DiagnosticArray, relative(DIAGNOSTICS), 10)

    def publish_joints(self, stamp: Any, position, velocity, effort) -> None:
        js = self._types['joint_state'](
            name=self.joint_names, position=list(position), velocity=list(velocity),
            effort=list(effort))
        js.header.stamp = stamp
        self.joint_states.publish(js)

    def publish_feet(self, stamp: Any, force, torque) -> None:
        """force, torque: (legs, 3) in each {leg}_foot frame, the load convention."""
        for k, leg in enumerate(self.legs):
            w = self._types['wrench']()
            w.header.stamp, w.header.frame_id = stamp, f'{leg}_foot'
            f, t = w.wrench.force, w.wrench.torque
            f.x, f.y, f.z = (float(v) for v in force[k])
            t.x, t.y, t.z = (float(v) for v in torque[k])
            self.wrench[leg].publish(w)

    def publish_imu(self, stamp: Any, quat_wxyz, gyro, accel) -> None:
        imu = self._types['imu']()
        imu.header.stamp, imu.header.frame_id = stamp, 'base_link'
        o, g, a = imu.orientation, imu.angular_velocity, imu.linear_acceleration
        o.w, o.x, o.y, o.z = (float(v) for v in quat_wxyz)
        g.x, g.y, g.z = (float(v) for v in gyro)
        a.x, a.y, a.z = (float(v) for v in accel)
        self.imu.publish(imu)

    def publish_pose(self, stamp: Any, position, quat_wxyz) -> None:
        self.pose.publish(pose_message(stamp, position, quat_wxyz))


def pose_message(stamp: Any, position, quat_wxyz) -> Any:
    """/body/pose of a tick: the torso in the world (PoseStamped, frame world)."""
    from geometry_msgs.msg import PoseStamped
    pose = PoseStamped()
    pose.header.stamp, pose.header.frame_id = stamp, 'world'
    p, r = pose.pose.position, pose.pose.orientation
    p.x, p.y, p.z = (float(v) for v in position)
    r.w, r.x, r.y, r.z = (float(v) for v in quat_wxyz)
    return pose


def import_message(type_name: str) -> type:
    """Return the message class for 'pkg/msg/Name' (or 'pkg/Name')."""
    parts = type_name.split('/')
    if len(parts) == 2:
        parts = [parts[0], 'msg', parts[1]]
    if len(parts) != 3 or not all(parts):
        raise ValueError(f'bad message type name {type_name!r}; expected pkg/msg/Name')
    module = importlib.import_module(f'{parts[0]}.{parts[1]}')
    try:
        return getattr(module, parts[2])
    except AttributeError:
        raise ValueError(f'no message {parts[2]!r} in {parts[0]}.{parts[1]}') from None
