"""Replay of a bag, and the sensor re-drive that checks controllers against recorded runs.

replay(): publishes a bag's topics (raw CDR, no deserialisation) with their recorded relative
timing scaled by 1/rate, /clock included as recorded; topic selection; loop.

redrive(): starts a fresh planner and six leg controllers with the bag's own experiment config,
feeds them the recorded sensor topics one tick at a time (lockstep: the next tick only once
all 18 joint commands of this one arrived) and compares their /joint_commands with the
recorded ones. In lockstep they must be identical: this is how a controller change is checked
against old data.
"""
from __future__ import annotations

from collections import defaultdict
from dataclasses import dataclass, field
from pathlib import Path
import sys
import time
from typing import Any, Dict, List, Optional, Sequence, Tuple

from hexapod_description.stamps import stamp_ns
from hexapod_interface import topics

from hexapod_recording.bag import bag_info, read_messages, require_topics, typestore
from hexapod_experiment.experiment import recorded_experiment
from hexapod_interface.ros_interface import import_message

# what redrive feeds fresh controllers: the clock and what a driver publishes but diagnostics
SENSOR_TOPICS = ('/clock',) + tuple(t for t in topics.types('driver') if t != '/diagnostics')


def replay(node, executor, bag: Path, rate: float = 1.0, topics: Optional[Sequence[str]] = None,
           loop: bool = False, wait_subscribers: int = 0, wait_timeout: float = 30.0,
           max_loops: int = 0, wait_ready: Sequence[str] = ()) -> Dict[str, int]:
    """Publish the bag's messages; returns the count published per topic.

    wait_subscribers: start once every topic has that many matched subscriptions. That is this
    side of the pairs only, so the clock of the replay starts once the first instant's
    messages are acknowledged by every matched subscription (which a subscription does once
    its side is matched too). wait_ready: and once these nodes (fully qualified names)
    announced on /graph/ready, which a node does when its own ends are matched
    (ros_interface.ReadinessGate): then nothing is lost to discovery.
    """
    from hexapod_interface.ros_interface import topic_qos, wait_for_acks

    from .graph import wait_for_graph
    if not rate > 0:
        raise ValueError('rate must be > 0')
    info = bag_info(bag)
    selected = [t for t in info['topics'] if topics is None or t in topics]
    unknown = set(topics or ()) - set(info['topics'])
    if unknown:
        raise ValueError(f'topics not in the bag: {", ".join(sorted(unknown))}')
    # latched topics (the robot model, the static transforms) latched again: a viewer that
    # starts later still gets them
    pubs = {t: node.create_publisher(import_message(info['topics'][t]['type']), t,
                                     topic_qos(t)) for t in selected}
    deadline = time.monotonic() + wait_timeout
    while wait_subscribers and time.monotonic() < deadline and not all(
            p.get_subscription_count() >= wait_subscribers for p in pubs.values()):
        executor.spin_once(timeout_sec=0.05)
    # matched here does not mean matched there yet: the first instant waits for its acks
    await_acks = bool(wait_subscribers) and not wait_ready
    if wait_ready:
        missing = wait_for_graph(node, executor, {}, wait_timeout, ready=wait_ready)
        if missing:
            raise ValueError(f'not ready within {wait_timeout:g} s: ' + '; '.join(missing))
    counts: Dict[str, int] = defaultdict(int)
    loops = 0
    while True:
        t0_bag = t0_wall = None
        for m in read_messages(bag, selected):
            if t0_bag is None:   # the clock starts with the first message, not the file open
                t0_bag, t0_wall = m.log_time, time.monotonic()
            elif await_acks and m.log_time > t0_bag:
                if not wait_for_acks(node, wait_timeout):
                    raise ValueError(f'the first messages were not acknowledged within '
                                     f'{wait_timeout:g} s')
                # the first instant was delivered now: the timing of the rest counts from here
                await_acks, t0_wall = False, time.monotonic()
            due = t0_wall + (m.log_time - t0_bag) * 1e-9 / rate
            while True:
                wait = due - time.monotonic()
                if wait <= 0:
                    break
                executor.spin_once(timeout_sec=min(wait, 0.05))
            pubs[m.topic].publish(m.data)
            counts[m.topic] += 1
        loops += 1
        if not loop or (max_loops and loops >= max_loops):
            break
    wait_for_acks(node)   # the last messages reach every subscriber before we return
    return dict(counts)


@dataclass
class RedriveResult:
    ticks: int = 0
    compared: int = 0
    identical: int = 0
    differences: List[str] = field(default_factory=list)
    timeouts: int = 0

    @property
    def ok(self) -> bool:
        return self.ticks > 0 and not self.differences and self.timeouts == 0 and \
            self.identical == self.compared

    def add(self, stamp: int, got: Optional[Dict[str, float]],
            recorded: Optional[Dict[str, float]], joints: Sequence[str]) -> None:
        """One tick: the commands the controllers sent (None: not all of them in time)
        against the recorded ones (None: none recorded); the first ten differences kept."""
        self.ticks += 1
        if got is None or len(got) < len(joints):
            self.timeouts += 1
        if recorded is None:
            return
        self.compared += 1
        got = got or {}
        if got == recorded:
            self.identical += 1
        elif len(self.differences) < 10:
            diff = {j: (recorded.get(j), got.get(j)) for j in joints
                    if recorded.get(j) != got.get(j)}
            self.differences.append(f't = {stamp * 1e-9:.3f} s: {diff}')


def _commands(messages, ts) -> Dict[int, Dict[str, float]]:
    """stamp -> joint -> position of JointState messages (CDR)."""
    out: Dict[int, Dict[str, float]] = defaultdict(dict)
    for m in messages:
        msg = ts.deserialize_cdr(m.data, m.msgtype)
        stamp = stamp_ns(msg.header.stamp)
        for name, pos in zip(msg.name, msg.position):
            out[stamp][name] = float(pos)
    return out


@dataclass
class RedriveInput:
    """What a re-drive takes from a bag: its experiment, the sensor messages of each tick
    (raw CDR, by stamp) and the commands recorded for each tick."""

    exp: Any
    types: Dict[str, str]
    ticks: Dict[int, List[Tuple[str, bytes]]]
    recorded: Dict[int, Dict[str, float]]


def redrive_input(bag: Path, legs_config: Optional[dict] = None) -> RedriveInput:
    info = bag_info(bag)
    exp = recorded_experiment(info, bag)
    if legs_config:
        exp.legs.update(legs_config)
    require_topics(info, bag, SENSOR_TOPICS + ('/joint_commands',))
    ticks: Dict[int, List[Tuple[str, bytes]]] = defaultdict(list)
    for m in read_messages(bag, SENSOR_TOPICS):
        ticks[m.log_time].append((m.topic, m.data))
    return RedriveInput(exp, {t: info['topics'][t]['type'] for t in SENSOR_TOPICS}, ticks,
                        _commands(read_messages(bag, ['/joint_commands']), typestore()))


CONTROLLERS = ('gait_planner', 'leg')     # the node kinds a re-drive starts


def redrive(bag: Path, logs: Path, timeout: float = 5.0, legs_config: Optional[dict] = None
            ) -> RedriveResult:
    """Drive fresh controllers (the planner and the legs) with the bag's sensors, one tick at
    a time, and compare their commands with the recorded ones."""
    from sensor_msgs.msg import JointState
    from hexapod_description.robot import JOINT_NAMES
    from hexapod_interface.ros_interface import INTERFACE_QOS

    from .graph import NODE_MODULES
    from .process_group import ProcessGroup
    from .session import DomainLock, RosSession

    data = redrive_input(bag, legs_config)
    lock = DomainLock()
    group = ProcessGroup(logs, lock.env())
    session = RosSession('redrive', lock.domain)
    node, executor = session.node, session.executor
    got: Dict[int, Dict[str, float]] = defaultdict(dict)

    def on_cmd(msg):
        stamp = stamp_ns(msg.header.stamp)
        for name, pos in zip(msg.name, msg.position):
            got[stamp][name] = float(pos)

    sub_cmd = node.create_subscription(JointState, 'joint_commands', on_cmd, INTERFACE_QOS)
    pubs = {t: node.create_publisher(import_message(data.types[t]), topics.relative(t),
                                     INTERFACE_QOS) for t in SENSOR_TOPICS}
    res = RedriveResult()
    try:
        _start_controllers(group, data.exp, node, executor, pubs, sub_cmd,
                           [NODE_MODULES[k] for k in CONTROLLERS])
        for stamp in sorted(data.ticks):
            for topic, raw in data.ticks[stamp]:
                pubs[topic].publish(raw)
            end = time.monotonic() + timeout
            while len(got.get(stamp, {})) < len(JOINT_NAMES) and time.monotonic() < end:
                executor.spin_once(timeout_sec=0.05)
            res.add(stamp, got.get(stamp), data.recorded.get(stamp), JOINT_NAMES)
    finally:
        group.stop()
        session.close()
        lock.release()
    return res


def _start_controllers(group, exp, node, executor, pubs, sub_cmd, modules) -> None:
    """Start the graph's nodes that run `modules` and wait until both ends of every pair are
    matched: the controllers announce theirs, `pubs` and `sub_cmd` are ours."""
    from hexapod_description.robot import LEGS

    from .graph import graph_commands, graph_parameters, wait_for_graph
    names = [n for n, (module, _) in graph_parameters(exp).items() if module in modules]
    commands = graph_commands(exp)
    for name in names:
        group.start(name, commands[name])

    def alive():
        dead = group.dead()
        if dead:
            raise RuntimeError(f'{dead[0]} died: {group.log_text(dead[0])[-1000:]}')
    n = len(names)          # the planner and the legs
    own = [(pubs['/joint_states'], n), (sub_cmd, len(LEGS)),
           (pubs['/clock'], n if exp.driver == 'sim' else 0)] + [
        (pubs[f'/feet/{leg}/wrench'], 1) for leg in LEGS]
    missing = wait_for_graph(node, executor, {}, 60.0, alive,
                             [topics.qualified(exp.namespace, name) for name in names], own)
    if missing:
        raise RuntimeError('the controllers did not connect within 60 s: '
                           + '; '.join(missing[:5]))


def main_replay(bag: str, rate: float, topics: Optional[List[str]], loop: bool,
                wait_subscribers: int = 0, wait_ready: Sequence[str] = ()) -> int:
    import rclpy
    from hexapod_interface.ros_interface import make_executor
    rclpy.init()
    node = rclpy.create_node('replay')
    executor = make_executor()
    executor.add_node(node)
    try:
        counts = replay(node, executor, Path(bag), rate, topics, loop, wait_subscribers,
                        wait_ready=wait_ready or ())
        print(f'replayed {sum(counts.values())} messages on {len(counts)} topics')
        return 0
    except KeyboardInterrupt:
        return 130
    except ValueError as e:
        print(f'replay: error: {e}', file=sys.stderr)
        return 2
    finally:
        executor.shutdown()
        node.destroy_node()
        rclpy.try_shutdown()
