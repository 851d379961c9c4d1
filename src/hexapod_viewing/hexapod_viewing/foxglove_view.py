"""A Foxglove WebSocket view of a run, live (`hexapod run --foxglove`) or from a bag
(`hexapod view BAG`), with foxglove-sdk; open it in Foxglove with "Open connection" at
ws://HOST:PORT and the layout in hexapod_state_publisher/config/foxglove_layout.json.

Every ROS topic goes out as it is (CDR, with its ros2msg schema): the robot from
/robot_description and /tf, the posture (/body/pose, /imu), the legs' states and targets for
the plots. Added as scene entities (foxglove.SceneUpdate): the terrain, as cubes in `world`
(/scene/terrain), and at each foot (/scene/feet, in the {leg}_foot frame) the force as an arrow
(2 cm per N, render.FORCE_SCALE) and a sphere: green in contact, orange while the stance began
with an early touchdown. A WebSocket does not latch: a latched topic's last message and the
terrain are sent again whenever a client subscribes to them.
"""
from __future__ import annotations

import math
import threading
import time
from typing import Any, Dict, Iterable, Optional, Tuple

import numpy as np

from hexapod_description.robot import LEGS
from hexapod_description.stamps import sec_nanosec
from hexapod_interface import topics as interface

from hexapod_recording.bag import stamp_reader, typestore
from hexapod_recording.ticks import parse_counts
from .render import CONTACT_RGBA, EARLY_RGBA, FORCE_RGBA, FORCE_SCALE

TERRAIN_TOPIC, FEET_TOPIC = '/scene/terrain', '/scene/feet'
DEFAULT_PORT = 8765


def arrow_quat(v: np.ndarray) -> Tuple[float, float, float, float]:
    """(x, y, z, w) of the rotation taking +x onto the direction of v (an arrow's pose)."""
    n = float(np.linalg.norm(v))
    if n == 0.0:
        return (0.0, 0.0, 0.0, 1.0)
    u = v / n
    w = 1.0 + u[0]                      # q = (1 + x.u, x cross u), normalised
    if w < 1e-9:                        # u = -x: half a turn about z
        return (0.0, 0.0, 1.0, 0.0)
    q = np.array([0.0, -u[2], u[1], w])
    q /= np.linalg.norm(q)
    return tuple(float(c) for c in q)   # type: ignore[return-value]


def terrain_boxes(scene_spec: str, robot_file: Optional[str] = None):
    """The terrain's boxes of a scene spec ([] for an MJCF file: its geometry is not parsed
    here)."""
    if scene_spec.endswith('.xml'):
        return []
    from hexapod_description.robot import load_robot
    from hexapod_description.scenes import make_scene
    robot = load_robot(robot_file) if robot_file else load_robot()
    return list(make_scene(scene_spec, {leg: tuple(robot.standing_foot(leg)[:2])
                                        for leg in LEGS}).boxes)


class FoxgloveView:
    """The WebSocket server and its channels; log_raw() takes each ROS message as CDR."""

    def __init__(self, scene_spec: str, robot_file: Optional[str] = None,
                 host: str = '127.0.0.1', port: int = DEFAULT_PORT, name: str = 'hexapod'
                 ) -> None:
        import foxglove
        from foxglove.channels import SceneUpdateChannel
        from foxglove.websocket import Capability, ServerListener
        self._fg = foxglove
        self.ts = typestore()
        self.channels: Dict[str, Any] = {}
        self._latched: Dict[str, Tuple[bytes, int]] = {}
        self._latched_topics = frozenset(interface.latched())
        self._lock = threading.Lock()
        self._feet: Dict[str, Dict[str, Any]] = {leg: dict(force=np.zeros(3), contact=False,
                                                           early=False) for leg in LEGS}
        self.terrain = SceneUpdateChannel(TERRAIN_TOPIC)
        self.feet = SceneUpdateChannel(FEET_TOPIC)
        self._boxes = terrain_boxes(scene_spec, robot_file)
        self._now = 0                   # the latest stamp logged (a bag: its sim time)
        self.subscribed = threading.Event()     # a client subscribed to something
        view = self

        class Listener(ServerListener):
            def on_subscribe(self, client, channel) -> None:
                view.subscribed.set()
                view._on_subscribe(channel.topic)

        # the Time capability: the server's time is the run's (sim) time, so Foxglove's
        # timeline is the run's, not the wall clock's
        self.server = foxglove.start_server(name=name, host=host, port=port,
                                            capabilities=[Capability.Time],
                                            server_listener=Listener())
        self.log_terrain(self._now)

    @property
    def port(self) -> int:
        return self.server.port

    @property
    def now(self) -> int:
        """The latest stamp logged (ns; a run's sim time)."""
        return self._now

    def _channel(self, topic: str, msgtype: str):
        ch = self.channels.get(topic)
        if ch is None:
            msgdef, _ = self.ts.generate_msgdef(msgtype, ros_version=2)
            ch = self.channels[topic] = self._fg.Channel(
                topic, message_encoding='cdr', schema=self._fg.Schema(
                    name=msgtype, encoding='ros2msg', data=msgdef.encode()))
        return ch

    def advertise(self, types: Dict[str, str]) -> None:
        """Channels for these topics before their first message (a client sees them all)."""
        for topic, msgtype in types.items():
            self._channel(topic, msgtype)

    def log_raw(self, topic: str, msgtype: str, data: bytes, stamp: int) -> None:
        """One ROS message (CDR) at `stamp` (ns), and the foot entities it changes."""
        self._channel(topic, msgtype).log(data, log_time=stamp)
        if stamp != self._now:
            self.server.broadcast_time(stamp)
        self._now = stamp
        if topic in self._latched_topics:
            with self._lock:
                self._latched[topic] = (data, stamp)
        parts = topic.split('/')
        if len(parts) == 4 and parts[2] in self._feet and parts[3] in ('wrench', 'state'):
            msg = self.ts.deserialize_cdr(data, msgtype)
            foot = self._feet[parts[2]]
            if parts[3] == 'wrench':
                f = msg.wrench.force
                foot['force'] = np.array([f.x, f.y, f.z])
            else:
                foot['contact'], foot['early'] = bool(msg.contact), bool(msg.early_touchdown)
                self._log_foot(parts[2], stamp)

    def _log_foot(self, leg: str, stamp: int) -> None:
        from foxglove.messages import (ArrowPrimitive, Pose, Quaternion, SceneEntity,
                                       SceneUpdate, SpherePrimitive, Timestamp, Vector3)
        foot = self._feet[leg]
        sec, nsec = sec_nanosec(stamp)
        force = foot['force']
        length = float(np.linalg.norm(force)) * FORCE_SCALE
        origin = Vector3(x=0.0, y=0.0, z=0.0)
        arrows = [ArrowPrimitive(pose=Pose(position=origin,
                                           orientation=Quaternion(**_xyzw(arrow_quat(force)))),
                                 shaft_length=length * 0.8, shaft_diameter=0.006,
                                 head_length=length * 0.2, head_diameter=0.014,
                                 color=_colour(FORCE_RGBA))] if length > 0.002 else []
        rgba = EARLY_RGBA if foot['early'] else CONTACT_RGBA
        spheres = [SpherePrimitive(pose=Pose(position=origin,
                                             orientation=Quaternion(x=0.0, y=0.0, z=0.0, w=1.0)),
                                   size=Vector3(x=0.03, y=0.03, z=0.03), color=_colour(rgba))
                   ] if foot['contact'] or foot['early'] else []
        self.feet.log(SceneUpdate(entities=[SceneEntity(
            timestamp=Timestamp(sec=sec, nsec=nsec), frame_id=f'{leg}_foot', id=leg,
            frame_locked=True, arrows=arrows, spheres=spheres)]), log_time=stamp)

    def log_terrain(self, stamp: int) -> None:
        from foxglove.messages import (CubePrimitive, Pose, Quaternion, SceneEntity,
                                       SceneUpdate, Vector3)
        from hexapod_description.mjcf import COLOURS
        colour = _colour(tuple(float(c) for c in COLOURS['terrain'].split()))
        cubes = []
        for box in self._boxes:
            w, x, y, z = (float(c) for c in box.quat())
            px, py, pz = (float(v) for v in box.pos)
            sx, sy, sz = (2.0 * float(h) for h in box.half_size)
            cubes.append(CubePrimitive(
                pose=Pose(position=Vector3(x=px, y=py, z=pz),
                          orientation=Quaternion(x=x, y=y, z=z, w=w)),
                size=Vector3(x=sx, y=sy, z=sz), color=colour))
        self.terrain.log(SceneUpdate(entities=[SceneEntity(frame_id='world', id='terrain',
                                                           cubes=cubes)]), log_time=stamp)

    def _on_subscribe(self, topic: str) -> None:
        if topic == TERRAIN_TOPIC:
            self.log_terrain(self._now)
            return
        with self._lock:
            latched = self._latched.get(topic)
        if latched is not None:
            self.channels[topic].log(latched[0], log_time=latched[1])

    def close(self) -> None:
        self.server.stop()


def _xyzw(q: Iterable[float]) -> Dict[str, float]:
    x, y, z, w = q
    return dict(x=x, y=y, z=z, w=w)


def _colour(rgba: Iterable[float]):
    from foxglove.messages import Color
    r, g, b, a = (float(c) for c in rgba)
    return Color(r=r, g=g, b=b, a=a)


def view_bag(bag, host: str = '127.0.0.1', port: int = DEFAULT_PORT, rate: float = 1.0,
             loop: bool = False, ready: Any = None, max_loops: int = 0,
             wait: Optional[float] = None) -> int:
    """Serve a bag's messages with their recorded timing scaled by 1/rate; returns the number
    sent. ready(view), if given, is called once the server listens (before the first
    message). wait: play only once a client subscribed (at most that many s; None: at
    once), so that a client that connects after a while sees the run from its start."""
    from hexapod_recording.bag import bag_info, read_messages
    from hexapod_experiment.experiment import recorded_experiment
    if not (math.isfinite(rate) and rate > 0):
        raise ValueError(f'rate must be a finite number > 0, got {rate}')
    info = bag_info(bag)
    exp = recorded_experiment(info, bag, required=False)
    view = FoxgloveView(exp.scene_spec() if exp else 'flat', host=host, port=port)
    view.advertise({t: v['type'] for t, v in info['topics'].items()})
    sent = loops = 0
    try:
        if ready is not None:
            ready(view)
        if wait is not None and not view.subscribed.wait(wait):
            raise TimeoutError(f'no Foxglove client subscribed within {wait:g} s')
        while True:
            start, first = time.monotonic(), None
            for m in read_messages(bag):
                first = m.log_time if first is None else first
                delay = start + (m.log_time - first) * 1e-9 / rate - time.monotonic()
                if delay > 0:
                    time.sleep(delay)
                view.log_raw(m.topic, m.msgtype, m.data, m.log_time)
                sent += 1
            loops += 1
            if not loop or (max_loops and loops >= max_loops):
                return sent
    finally:
        view.close()


def _write_atomically(path: str, text: str) -> None:
    import os
    with open(f'{path}.tmp', 'w') as f:
        f.write(text)
    os.replace(f'{path}.tmp', path)


def _announce_when_matched(node: Any, view: FoxgloveView, wanted: list, url: str,
                           ready_file: Optional[str], client_file: Optional[str]) -> None:
    """Once every (subscription, n) of `wanted` is matched (ros_interface.matched): write
    `ready_file`, then `client_file` once a client subscribed (checked every 50 ms)."""
    from hexapod_interface.ros_interface import matched
    from rclpy.clock import Clock, ClockType

    def check() -> None:
        if not matched(wanted):
            return
        timer.cancel()
        if ready_file:
            _write_atomically(ready_file, url + '\n')
        if client_file:
            threading.Thread(target=lambda: view.subscribed.wait() and _write_atomically(
                client_file, 'subscribed\n'), daemon=True).start()
    timer = node.create_timer(0.05, check, clock=Clock(clock_type=ClockType.STEADY_TIME))


def live(scene_spec: str, robot_file: Optional[str], host: str, port: int,
         args: Optional[list] = None, ready_file: Optional[str] = None,
         client_file: Optional[str] = None,
         publishers: Optional[Dict[str, int]] = None) -> int:
    """The live view: a node (`foxglove`) that takes every topic of the interface as raw CDR
    (latched ones with transient local durability) and serves it; runs until shut down.
    Once it serves and each topic of `publishers` (topic -> n) has n matched publishers,
    `ready_file` (if given) holds its ws:// address, written atomically: the condition an
    orchestrator waits for (a tick sent before the view's reader matched the writer would
    never reach it); once a client subscribed after that, so does `client_file` (`run
    --foxglove --wait-client` starts the clock then).

    A message without a stamp of its own (/robot_description) is logged at the run's time,
    the latest stamp seen (0 before the first tick), not at the wall clock's: Foxglove's
    timeline is the run's."""
    import rclpy
    from hexapod_interface.ros_interface import die_with_parent, INTERFACE_QOS, LATCHED_QOS
    from hexapod_interface.ros_interface import import_message, make_executor, spin
    rclpy.init(args=args)
    die_with_parent()
    view = FoxgloveView(scene_spec, robot_file, host, port)
    node = rclpy.create_node('foxglove')
    types = interface.types()
    view.advertise(types)
    stamps = {t: stamp_reader(view.ts, m) for t, m in types.items()}

    def forward(topic: str, data: bytes) -> None:
        read = stamps[topic]
        stamp = read(data) if read else None
        view.log_raw(topic, types[topic], data, view.now if stamp is None else stamp)
    subs = {}
    for topic, msgtype in types.items():
        # relative: in the graph's namespace (the ROS arguments may set one)
        subs[topic] = node.create_subscription(
            import_message(msgtype), interface.relative(topic),
            lambda data, topic=topic: forward(topic, data),
            LATCHED_QOS if topic in interface.latched() else INTERFACE_QOS, raw=True)
    url = f'ws://{host}:{view.port}'
    print(f'foxglove: serving {url}', flush=True)
    _announce_when_matched(node, view, [(subs.get(t), n) for t, n in (publishers or {}).items()],
                           url, ready_file, client_file)
    executor = make_executor()
    executor.add_node(node)
    try:
        spin(executor)
    except KeyboardInterrupt:
        pass
    finally:
        view.close()
        node.destroy_node()
        rclpy.try_shutdown()
    return 0


def main(argv: Optional[list] = None) -> int:
    import argparse
    import sys
    p = argparse.ArgumentParser(prog='python -m hexapod_viewing.foxglove_view',
                                description='serve the running graph to Foxglove')
    p.add_argument('--scene', default='flat', help='scene spec (the terrain to draw)')
    p.add_argument('--robot-file', default=None, help='robot YAML (default: packaged)')
    p.add_argument('--host', default='127.0.0.1', help='address to listen on')
    p.add_argument('--port', type=int, default=DEFAULT_PORT, help='port (0: any free one)')
    p.add_argument('--ready-file', default=None,
                   help='once serving, write the ws:// address to this file')
    p.add_argument('--client-file', default=None,
                   help='once a client subscribed, write this file')
    p.add_argument('--wait-publishers', nargs='*', default=[], metavar='TOPIC:N',
                   help='ready once each TOPIC has N matched publishers')
    a, ros_args = p.parse_known_args(sys.argv[1:] if argv is None else argv)
    try:
        publishers = parse_counts(a.wait_publishers)
    except ValueError as e:
        p.error(f'--wait-publishers: {e}')
    unknown = sorted(set(publishers) - set(interface.types()))
    if unknown:
        p.error(f'--wait-publishers: not a topic of the interface: {", ".join(unknown)}')
    return live(a.scene, a.robot_file, a.host, a.port, ros_args, a.ready_file,
                a.client_file, publishers)


if __name__ == '__main__':
    raise SystemExit(main())
