"""Real-robot driver: the robot interface (docs/robot_interface.md) over 18 Hiwonder LX-16A
bus servos on one half-duplex serial bus at 115200 baud (protocol.py, bus.py), the servo
config's joint map (config.py, data/servos_lx16a.yaml). No sensor board: no foot force, no
IMU, no body pose; the servos report position only.

Every tick (wall clock, control_rate): one POS_READ per servo (the bus has no SYNC or BULK
read), publish /joint_states (position measured; velocity the difference of this tick's and
the last tick's positions over their read times, dq = (q_k - q_k-1) / (t_k - t_k-1), 0 at the
first; effort 18 zeros: `effort: none`), then one MOVE_TIME_WRITE per servo in one burst
(time `move_time`: 0 moves at once, the interface's hold; the period ramps the servo over the
tick, as the interface's linear interpolation), after one health reading (a servo's
temperature or voltage, alternately, the servos in turn: before the writes, which it would
otherwise wait for on the wire). At start it announces what the robot has on
/robot/capabilities (latched: foot_force none, imu false, effort none, position measured).

Joint limits (robot file) are enforced before anything is written (beyond them: clamped;
malformed commands rejected: hexapod_interface.CommandFilter, the sim bridge's policy).
Safety (hexapod_dynamixel.faults.Safety's decisions, as the Dynamixel driver): torque off
(LOAD_OR_UNLOAD_WRITE 0 to every servo) on shutdown, when the command watchdog expires
(commands resume -> torque back on, holding where the joints are), when a servo's
temperature or voltage leaves max_temperature / [min_voltage, max_voltage] (faulted until
restart), and after max_failed_ticks ticks in a row without every servo's position (each
failed read retried once). An LX-16A reports no fault state (its LED_ERROR commands configure
the LED's alarms, they do not read a fault), so there is no hardware-error path. A goal is
never written with the torque off: a move command may load an unloaded servo.
"""
from __future__ import annotations

from collections import Counter
from dataclasses import replace
import statistics
import time
from typing import List, Optional

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from hexapod_description.parameters import COMMAND_TIMEOUT, CONTROL_RATE, RUN_DURATION
from hexapod_description.robot import JOINT_NAMES, LEGS, load_robot
from hexapod_dynamixel.faults import HealthLimits, Safety
from hexapod_dynamixel.units import joint_limits
from hexapod_interface.command_filter import CommandFilter
from hexapod_interface.ros_interface import COMMAND_READER_QOS, declare, declare_param
from hexapod_interface.ros_interface import guard_parameters, InterfacePublishers
from hexapod_interface.ros_interface import LATCHED_QOS, run_node, wait_for_acks
from hexapod_interface.topics import CAPABILITIES, JOINT_COMMANDS, relative
import rclpy
from rclpy.executors import Executor
from rclpy.node import Node
from sensor_msgs.msg import JointState
from std_msgs.msg import String

from . import protocol as P
from .bus import Bus, DEFAULT_RATE
from .config import load_config

RATE = replace(CONTROL_RATE, default=DEFAULT_RATE, description=(
    'control ticks per second (Hz); an LX-16A bus of 18 servos at 115200 baud on a USB '
    'adapter fits 12.5 Hz, not 20 (bus.py, docs/hardware.md)'))


class Lx16aDriver(Node):

    def __init__(self, **node_kwargs) -> None:
        super().__init__(node_kwargs.pop('node_name', 'lx16a_driver'), **node_kwargs)
        ro = dict(read_only=True)
        self.port_name = declare(self, 'port', '/dev/ttyUSB0', 'servo bus serial port', **ro)
        servo_config = declare(self, 'servo_config', '', 'servo config YAML; empty: the '
                               'packaged servos_lx16a.yaml', **ro)
        rate = declare_param(self, RATE)
        self.command_timeout = declare_param(self, COMMAND_TIMEOUT)
        self.max_failed_ticks = declare(self, 'max_failed_ticks', 5, 'consecutive failed bus '
                                        'ticks before going safe (torque off)', **ro)
        self.duration = declare_param(self, RUN_DURATION)
        robot_file = declare(self, 'robot_file', '', 'robot parameter YAML; empty: the servo '
                             "config's robot, else packaged", **ro)
        self.move_time = declare(self, 'move_time', 0.0, 's the servos take to each goal '
                                 '(MOVE_TIME_WRITE); 0: at once', (0.0, 1.0), **ro)
        self.bus_timeout = declare(self, 'bus_timeout', 0.01, 's a read waits for its answer',
                                   (0.001, 0.5), **ro)
        self.config = load_config(servo_config)
        health = self._declare_limits()
        guard_parameters(self)          # after every declaration (it logs each change)
        self.period = 1.0 / rate
        robot = load_robot(robot_file or self.config.robot or None)
        self.limits = joint_limits(robot)
        self.config.check_reach(self.limits)
        self.filter = CommandFilter(self.limits)
        self.servos = self.config.ordered()
        self.ids = [s.servo_id for s in self.servos]
        self.stats = Counter()
        self.safety = Safety(health, self.command_timeout, self.max_failed_ticks)
        self.torque_on = False
        self.targets: Optional[List[float]] = None
        self._last_q: Optional[List[float]] = None
        self._last_t = 0.0
        self._last_cmd: Optional[float] = None
        self._first_cmd: Optional[float] = None   # the run's duration counts from it
        self._health_next = 0       # the reading the next tick takes: servo k // 2, k % 2
        self._readings = {}         # joint -> {TEMP_READ: deg C, VIN_READ: V}, the latest
        self.bus_ms: List[float] = []   # the last ticks' bus time (ms)
        self.wire_ms: List[float] = []  # the last ticks' bytes at the config's baud (ms)
        self._open_port()
        self.out = InterfacePublishers(self, LEGS, JOINT_NAMES)
        self._announce(robot_file or self.config.robot or 'hexapod')
        self.create_subscription(JointState, relative(JOINT_COMMANDS), self._on_command,
                                 COMMAND_READER_QOS)
        for _ in range(2 * len(self.servos)):    # every servo's health before torque on
            self._read_health()
        if not self.faulted:
            q = self._positions()
            if q is None:
                raise ValueError(f'servos on {self.port_name} did not answer POS_READ')
            self._torque(True, q)
        self.get_logger().info(f'{len(self.ids)} LX-16A servos on {self.port_name} at '
                               f'{self.config.baudrate} baud, {rate:g} Hz')

    @property
    def faulted(self) -> str:
        """Why the driver went safe ('' while it has not)."""
        return self.safety.faulted

    def _declare_limits(self) -> HealthLimits:
        c = self.config
        return HealthLimits(
            declare(self, 'max_temperature', c.max_temperature, 'deg C at which a servo '
                    'makes the driver go safe (the servo config\'s)', (0.0, 150.0),
                    read_only=True),
            declare(self, 'min_voltage', c.voltage_range[0], 'V below which a servo makes the '
                    'driver go safe (the servo config\'s)', (0.0, 48.0), read_only=True),
            declare(self, 'max_voltage', c.voltage_range[1], 'V above which a servo makes the '
                    'driver go safe (the servo config\'s)', (0.0, 48.0), read_only=True))

    def _announce(self, robot: str) -> None:
        """What this robot has, latched: the servo config's capabilities."""
        self._caps_pub = self.create_publisher(String, relative(CAPABILITIES), LATCHED_QOS)
        self._caps_pub.publish(String(data=self.config.capabilities.to_yaml(
            robot=robot, driver=self.get_name(), servo_model='lx16a', protocol='lx16a')))

    # ---------------------------------------------------------------------------- the bus
    def _open_port(self) -> None:
        """The port, and every servo answering its ID_READ (up to 5 tries each)."""
        import serial
        self.port = serial.Serial(self.port_name, self.config.baudrate, timeout=0.002)
        self.bus = Bus(self.port, self.bus_timeout, self.config.baudrate)
        absent = []
        for i in self.ids:
            if not any(self.bus.read(i, P.ID_READ) == i for _ in range(5)):
                absent.append(i)
        if absent:
            self.port.close()
            raise ValueError(f'servos not answering on {self.port_name}: ids {absent}')

    def _positions(self) -> Optional[List[float]]:
        """Every joint's angle (JOINT_NAMES order), None if a servo did not answer."""
        before = self.bus.read_errors
        read = self.bus.positions(self.ids)
        self.stats['bus_read_errors'] += self.bus.read_errors - before
        if any(v is None for v in read.values()):
            return None
        return [s.to_angle(read[s.servo_id]) for s in self.servos]

    def _torque(self, on: bool, q: Optional[List[float]] = None) -> None:
        """Torque off, or on holding `q` (the goals written first: a servo loaded with an
        old goal would jump to it)."""
        if on:
            self.targets = list(q)
            self._write_goals()
        self.bus.load(self.ids, on)
        self.torque_on = on
        self.get_logger().info(f'torque {"on" if on else "off"}')

    def _read_health(self) -> None:
        """One servo's temperature or voltage (the servos in turn, each item in turn); out of
        the limits, the driver goes safe."""
        k = self._health_next
        self._health_next = (k + 1) % (2 * len(self.servos))
        s = self.servos[k // 2]
        which = (P.TEMP_READ, P.VIN_READ)[k % 2]
        value = self.bus.health(s.servo_id, which)
        if value is None:
            self.stats['health_read_errors'] += 1
            return
        reading = self._readings.setdefault(s.joint, {})
        reading[which] = value
        if len(reading) == 2:       # both known: the servo's health
            self._go_safe(self.safety.health_reading(s.joint, s.servo_id, reading[P.VIN_READ],
                                                     reading[P.TEMP_READ]))

    def _write_goals(self) -> None:
        goals = []
        for s, target in zip(self.servos, self.targets):
            lo, hi = self.limits[s.joint]
            goals.append((s.servo_id, s.to_position(min(max(target, lo), hi))))  # limits 1st
        self.bus.move(goals, int(round(self.move_time * 1000)))

    # ------------------------------------------------------------------------ commands
    def _on_command(self, msg: JointState) -> None:
        res = self.filter.check(msg.name, msg.position, msg.velocity, msg.effort)
        if not res.ok:
            self.get_logger().warning(f'rejected command: {res.reason}',
                                      throttle_duration_sec=2.0)
            return
        if self.targets is None:
            return
        for name, value in res.targets.items():
            self.targets[JOINT_NAMES.index(name)] = value
        self._last_cmd = time.monotonic()
        if self._first_cmd is None:
            self._first_cmd = self._last_cmd

    # ---------------------------------------------------------------------------- ticks
    def tick(self) -> None:
        start, bytes0 = time.monotonic(), self.bus.bytes
        q = self._positions()
        self._go_safe(self.safety.bus_tick(q is not None))
        if q is None:
            self.stats['failed_ticks'] += 1
            return
        dq = [0.0] * len(q) if self._last_q is None or start <= self._last_t else [
            (a - b) / (start - self._last_t) for a, b in zip(q, self._last_q)]
        self._last_q, self._last_t = q, start
        if self.targets is None:
            self.targets = list(q)      # hold the posture found at start
        self.out.publish_joints(self.get_clock().now().to_msg(), q, dq, [0.0] * len(q))
        self._read_health()     # before the writes: it would wait for them on the wire
        self._watchdog(start, q)
        if self.torque_on and not self.faulted:
            self._write_goals()
        self.stats['ticks'] += 1
        self.bus_ms.append((time.monotonic() - start) * 1e3)
        del self.bus_ms[:-200]
        self.wire_ms.append(P.wire_seconds(self.bus.bytes - bytes0, self.config.baudrate) * 1e3)
        del self.wire_ms[:-200]

    def _watchdog(self, now: float, q: List[float]) -> None:
        since = None if self._last_cmd is None else now - self._last_cmd
        want = self.safety.watchdog(since, self.torque_on)
        if want is False:
            self.stats['watchdog_trips'] += 1
            self.get_logger().warning(f'no command for {since:.2f} s: torque off')
            self._torque(False)
            self.publish_stats()        # a trip is on /diagnostics at once
        elif want is True:
            self._torque(True, q)

    def _go_safe(self, why: Optional[str]) -> None:
        """Torque off for `why` (Safety's reason; None: nothing to do), on /diagnostics at
        once."""
        if why is None:
            return
        self.stats['faults'] += 1
        self.get_logger().error(f'going safe (torque off): {why}')
        self._torque(False)
        if hasattr(self, 'out'):
            self.publish_stats()

    def bus_values(self) -> dict:
        """The bus's share of a tick (ms): measured on the port (median, p95, max of the last
        200 ticks) and the last tick's bytes at the baud rate (x 10 / baud)."""
        times = sorted(self.bus_ms)
        if not times:
            return {}
        return dict(bus_ms_median=f'{statistics.median(times):.2f}',
                    bus_ms_p95=f'{times[int(0.95 * (len(times) - 1))]:.2f}',
                    bus_ms_max=f'{times[-1]:.2f}',
                    wire_ms_per_tick=f'{statistics.median(self.wire_ms):.2f}')

    def publish_stats(self) -> None:
        st = DiagnosticStatus(name='lx16a_driver', hardware_id=self.port_name)
        st.level = DiagnosticStatus.ERROR if self.faulted else DiagnosticStatus.OK
        st.message = self.faulted or 'ok'
        values = dict(self.stats)
        values.update(rejected_commands=self.filter.rejected_total,
                      clamped_joints=self.filter.clamped, torque_enabled=self.torque_on,
                      checksum_errors=self.bus.parser.checksum_errors,
                      **{f'rejected_{k}': v for k, v in self.filter.rejected.items()},
                      **self.bus_values(), **self.safety.values())
        st.values = [KeyValue(key=k, value=str(v)) for k, v in values.items()]
        arr = DiagnosticArray(status=[st])
        arr.header.stamp = self.get_clock().now().to_msg()
        self.out.diagnostics.publish(arr)

    def run(self, executor: Executor) -> None:
        next_tick = time.monotonic()
        next_stats = next_tick + 1.0
        while rclpy.ok(context=self.context):
            now = time.monotonic()
            if self.duration and self._first_cmd is not None and \
                    now - self._first_cmd >= self.duration:
                break
            if now >= next_stats:
                next_stats = now + 1.0
                self.publish_stats()
            if now < next_tick:
                executor.spin_once(timeout_sec=next_tick - now)
                continue
            if now - next_tick > self.period:
                self.stats['late_ticks'] += 1
                next_tick = now
            self.tick()
            next_tick += self.period
            # the commands that came during the tick, even when the next one is due already
            for _ in range(3 * len(LEGS)):
                executor.spin_once(timeout_sec=0.0)
        self.publish_stats()
        if rclpy.ok(context=self.context):
            wait_for_acks(self)   # the last tick reaches every subscriber before we exit

    def close(self) -> None:
        try:
            self._torque(False)
        finally:
            self.port.close()
        self.get_logger().info('stats: ' + ', '.join(f'{k}={v}' for k, v in
                                                     sorted(self.stats.items())))


def main(args=None) -> int:
    return run_node(Lx16aDriver, 'lx16a_driver', args)


if __name__ == '__main__':
    raise SystemExit(main())
