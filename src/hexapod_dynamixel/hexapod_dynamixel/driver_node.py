"""Real-robot driver: the robot interface (docs/robot_interface.md) over 18 Dynamixel servos
(Protocol 2.0 X series, or Protocol 1.0 AX/MX, as the servo config says; the official
dynamixel-sdk, bus.py) and, when the robot has one, the foot-force/IMU board (sensor_board.py).

Every tick (wall clock, control_rate): the servos' present position, speed and effort (a
SYNC_READ, a BULK_READ or a READ each: bus.py), one sample from the board if there is one,
publish /joint_states, /feet/<leg>/wrench, /imu, /body/pose (what the board has); then one
SYNC_WRITE of the goal positions. At start it announces what the robot has on
/robot/capabilities (latched, capabilities.py), from the servo config. Joint
limits (robot.yaml) are enforced before anything is written (commands beyond them are
clamped, malformed ones rejected: the policy of the sim bridge). Safety: torque is switched
off on shutdown, when the command watchdog expires (commands resume -> torque back on,
holding where the joints are), and when a servo reports a hardware error (overload,
overheating, ...; the run is then faulted until restart), when a servo's temperature or
voltage leaves its limits (max_temperature, min_voltage, max_voltage; the model's specified
range by default; one servo's health is read each tick, in turn) or when max_failed_ticks
ticks in a row failed on the bus (CRC errors, timeouts; each failed read is retried once).
The decisions are faults.py's (Safety); this node reads, acts and reports them.

Touchdown without foot sensors: a servo config whose capabilities say `foot_force:
estimated` (a PhantomX's, set so: the stock servos_phantomx.yaml says none) has no load
cells, and the driver publishes every tick's /feet/<leg>/wrench from the joints it read
(EstimatedFeet below: the foot force

    F = J^-T ((M(q) + A) q'' + b q' + f_c tanh(q' / 0.05 rad/s) - tau - tau_g(q))

of hexapod_description.leg_statics, its eq. S2, in {leg}_foot, torque zero), with the tick's
stamp and frames, as a sensor board's load cells would be. The servo's A, b and f_c are the
robot file's `servo` (the ideal servo of the MJCF the emulator simulates; robot.yaml's
`servo_models.ax12a` differs only in values that are themselves assumptions, not an
identification). Gravity is taken along the board's IMU orientation when a board gives one,
else upright. The estimate is exact for a servo that reports its period's mean torque (S3);
a driver reads each servo once a tick, a point sample, and with it the servo's transients
inside the period (it chases the stepped goal) are aliased into F: in the simulator at 20 Hz
a swinging foot then reads more than the 1 N touchdown threshold in about half of its ticks
(docs/hardware.md, Touchdown without foot sensors, which has the numbers).
"""
from __future__ import annotations

from collections import Counter
from pathlib import Path
import time
from typing import List, Optional, Sequence

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from hexapod_interface.command_filter import CommandFilter
from hexapod_description.leg_statics import FootForceEstimator, UPRIGHT
from hexapod_description.parameters import COMMAND_TIMEOUT, CONTROL_RATE, RUN_DURATION
from hexapod_description.robot import JOINT_NAMES, LEGS, load_robot, RobotParams
from hexapod_interface.ros_interface import COMMAND_READER_QOS, declare, declare_param
from hexapod_interface.ros_interface import guard_parameters, InterfacePublishers
from hexapod_interface.ros_interface import LATCHED_QOS, run_node, wait_for_acks
from hexapod_interface.topics import CAPABILITIES, JOINT_COMMANDS, relative
import numpy as np
import rclpy
from rclpy.executors import Executor
from rclpy.node import Node
from sensor_msgs.msg import JointState
from std_msgs.msg import String

from .bus import open_port, ServoBus
from .faults import fault_names, HealthLimits, Safety
from .models import PROTOCOL_ERRORS
from .sensor_board import FLAG_IMU, FLAG_POSE, frame, FrameParser, REQUEST, SAMPLE, Sample
from .units import joint_limits, load_servo_config


class EstimatedFeet:
    """The feet's forces of a robot without load cells (capabilities foot_force: estimated),
    tick by tick from the joints the driver read: leg_statics.FootForceEstimator (eq. S2,
    its differences of angles and speeds between ticks, S3) with the robot file's `servo`,
    gravity along the last IMU orientation a board gave (upright without one)."""

    def __init__(self, robot: RobotParams) -> None:
        self.estimator = FootForceEstimator(robot, robot.servo)
        self.imu_quat: Sequence[float] = UPRIGHT
        self.torque = np.zeros((len(LEGS), 3))     # three joints give a force, no moment

    def orient(self, quat_wxyz: Sequence[float]) -> bool:
        """Take a board's IMU orientation (w x y z) for gravity; one that is not finite or
        not near a unit quaternion (|q| <= 0.5: the estimator's refusal) is ignored, the
        last one kept. Whether it was taken."""
        q = np.asarray(quat_wxyz, float)
        if q.shape != (4,) or not np.all(np.isfinite(q)) or not np.linalg.norm(q) > 0.5:
            return False
        self.imu_quat = tuple(q)
        return True

    def forces(self, t: float, q: Sequence[float], dq: Sequence[float],
               tau: Sequence[float]) -> np.ndarray:
        """(legs, 3) foot forces (N, {leg}_foot, the load convention) at time t (s, the
        tick's read) from the 18 joints' angles, speeds and efforts in JOINT_NAMES order."""
        return self.estimator.update(t, q, dq, tau, self.imu_quat)


class DynamixelDriver(Node):

    def __init__(self, **node_kwargs) -> None:
        super().__init__(node_kwargs.pop('node_name', 'dynamixel_driver'), **node_kwargs)
        ro = dict(read_only=True)
        self.port_name = declare(self, 'port', '/dev/ttyUSB0', 'servo bus serial port', **ro)
        self.sensor_port = declare(self, 'sensor_port', '/dev/ttyACM0', 'sensor board port',
                                   **ro)
        servo_config = declare(self, 'servo_config', '', 'servos.yaml, or a packaged one by '
                               'name (phantomx); empty: the packaged servos.yaml', **ro)
        rate = declare_param(self, CONTROL_RATE)
        self.command_timeout = declare_param(self, COMMAND_TIMEOUT)
        self.max_failed_ticks = declare(self, 'max_failed_ticks', 5, 'consecutive failed bus '
                                        'ticks before going safe (torque off)', **ro)
        self.duration = declare_param(self, RUN_DURATION)
        robot_file = declare(self, 'robot_file', '', 'robot parameter YAML; empty: the servo '
                             "config's robot, else packaged", **ro)
        self.config = load_servo_config(servo_config)
        health_limits = self._declare_limits()     # their defaults: the config's model
        guard_parameters(self)          # after every declaration (it logs each change)
        self.period = 1.0 / rate
        missing = [j for j in JOINT_NAMES if j not in self.config.servos]
        if missing:
            raise ValueError(f'servo config lacks joints {missing}')
        caps = self.config.capabilities
        self.has_board = caps.foot_force == 'measured' or caps.imu or caps.body_pose
        robot = load_robot(robot_file or self.config.robot or None)
        self.feet = EstimatedFeet(robot) if caps.foot_force == 'estimated' else None
        self.limits = joint_limits(robot)
        self.filter = CommandFilter(self.limits)
        self.servos = [self.config.servos[j] for j in JOINT_NAMES]
        self.ids = [s.dxl_id for s in self.servos]
        self.stats = Counter()
        self.safety = Safety(health_limits, self.command_timeout, self.max_failed_ticks)
        self.torque_on = False
        self.targets: Optional[List[float]] = None
        self._last_cmd: Optional[float] = None
        self._first_cmd: Optional[float] = None   # the run's duration counts from it
        self._health_next = 0       # the servo whose health the next tick reads
        self._seq = 0
        self._open_ports()
        self.out = InterfacePublishers(self, LEGS, JOINT_NAMES)
        self._announce(robot_file or self.config.robot or 'hexapod')
        self.create_subscription(JointState, relative(JOINT_COMMANDS), self._on_command,
                                 COMMAND_READER_QOS)
        for _ in self.servos:       # every servo's health before the torque goes on
            self._read_health()
        if not self.faulted:
            self._torque(True)
        board = f'sensor board on {self.sensor_port}' if self.has_board else 'no sensor board'
        self.get_logger().info(f'{len(self.ids)} {self.config.model.name} servos (Protocol '
                               f'{self.config.protocol:g}) on {self.port_name}, {board}, '
                               f'{rate:g} Hz')

    @property
    def faulted(self) -> str:
        """Why the driver went safe ('' while it has not)."""
        return self.safety.faulted

    def _declare_limits(self) -> HealthLimits:
        """The health limits, their defaults the servo model's specified range (models.py:
        e-Manual, the model's Specifications table)."""
        d = HealthLimits.of(self.config.model)
        name = self.config.model.name
        return HealthLimits(
            declare(self, 'max_temperature', d.max_temperature, 'deg C at which a servo '
                    f'makes the driver go safe ({name}: {d.max_temperature:g}, its '
                    'e-Manual operating temperature)', (0.0, 150.0), read_only=True),
            declare(self, 'min_voltage', d.min_voltage, 'V below which a servo makes the '
                    f'driver go safe ({name}: {d.min_voltage:g}, its e-Manual input '
                    'voltage)', (0.0, 48.0), read_only=True),
            declare(self, 'max_voltage', d.max_voltage, 'V above which a servo makes the '
                    f'driver go safe ({name}: {d.max_voltage:g}, its e-Manual input '
                    'voltage)', (0.0, 48.0), read_only=True))

    def _announce(self, robot: str) -> None:
        """What this robot has, latched (capabilities.py): the servo config's hardware."""
        self._caps_pub = self.create_publisher(String, relative(CAPABILITIES), LATCHED_QOS)
        self._caps_pub.publish(String(data=self.config.capabilities.to_yaml(
            robot=robot, driver=self.get_name(), servo_model=self.config.model.name,
            protocol=self.config.protocol)))

    # ---------------------------------------------------------------------------- the bus
    def _ping(self, servo: int, tries: int = 5, pause: float = 0.05) -> Optional[int]:
        """The servo's model number, None if it does not answer. A busy bus (or a busy host)
        can let a status packet time out, and its late bytes then spoil the next read: up to
        `tries` pings, the input cleared and a pause between."""
        for k in range(tries):
            number = self.bus.ping(servo)
            if number is not None:
                return number
            time.sleep(pause)
            self.port.clearPort()
        return None

    def _open_ports(self) -> None:
        import dynamixel_sdk as dxl
        import serial
        self.dxl = dxl
        self.port = open_port(dxl, self.port_name, self.config.baudrate)
        self.bus = ServoBus(dxl, self.port, self.config.protocol, self.config.model, self.ids)
        numbers = {i: self._ping(i) for i in self.ids}
        absent = [i for i, n in numbers.items() if n is None]
        wrong = {i: n for i, n in numbers.items() if n is not None and
                 n != self.config.model.number}
        if absent or wrong:
            self.port.closePort()
            raise ValueError(f'servos not answering on {self.port_name}: ids {absent}' if
                             absent else f'servos of another model than the config\'s '
                             f'{self.config.model.name} (model number '
                             f'{self.config.model.number}): {wrong} (id: model number)')
        self.board = None
        if self.has_board:
            if not Path(self.sensor_port).exists():
                raise ValueError(f'sensor board port {self.sensor_port} does not exist')
            self.board = serial.Serial(self.sensor_port, 115200, timeout=0.02)
        self.frames = FrameParser()

    def _torque(self, on: bool) -> None:
        self.stats['torque_write_errors'] += self.bus.torque(on)
        self.torque_on = on
        self.get_logger().info(f'torque {"on" if on else "off"}')

    def _read_health(self) -> None:
        """One servo's voltage and temperature, the servos in turn (a READ: bus.health);
        out of the limits, the driver goes safe."""
        s = self.servos[self._health_next]
        self._health_next = (self._health_next + 1) % len(self.servos)
        h = self.bus.health(s.dxl_id)
        if h is None:
            self.stats['health_read_errors'] += 1
            return
        self._go_safe(self.safety.health_reading(s.joint, s.dxl_id, h.voltage,
                                                 h.temperature))

    def _bus_read(self):
        """Every servo's present block and error byte (bus.py), or None if it failed."""
        before = self.bus.read_errors
        out = self.bus.read()
        self.stats['bus_read_errors'] += self.bus.read_errors - before
        return out

    def _read_board(self) -> Optional[Sample]:
        self._seq = (self._seq + 1) & 0xFF
        self.board.reset_input_buffer()
        self.board.write(frame(REQUEST, self._seq))
        deadline = time.monotonic() + 0.03
        while time.monotonic() < deadline:
            data = self.board.read(512)
            for f in self.frames.feed(data):
                if f.ftype == SAMPLE and f.seq == self._seq:
                    try:
                        s = Sample.decode(f.payload)
                    except ValueError:
                        continue
                    if np.all(np.isfinite(s.force)):
                        return s
        self.stats['board_timeouts'] += 1
        return None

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
        now = time.monotonic()
        read = self._bus_read() or self._bus_read()       # one retry
        self._go_safe(self.safety.bus_tick(read is not None))
        if read is None:
            self.stats['failed_ticks'] += 1
            return
        q, dq, tau = self._joints(read)
        if self.targets is None:
            self.targets = list(q)      # hold the posture found at start
        stamp = self.get_clock().now().to_msg()
        self.out.publish_joints(stamp, q, dq, tau)
        self._publish_sensors(stamp, now, q, dq, tau)
        self._watchdog(now, q)
        if self.torque_on and not self.faulted:
            self._write_goals()
        self._read_health()
        self.stats['ticks'] += 1

    def _publish_sensors(self, stamp, now: float, q, dq, tau) -> None:
        """The board's sample (what the capabilities claim of it: the load cells' forces
        when foot_force is measured, the IMU, a pose when flagged) and, foot_force
        estimated, the feet's forces from this tick's joints (EstimatedFeet), all at the
        tick's stamp."""
        caps = self.config.capabilities
        sample = self._read_board() if self.board is not None else None
        if sample is not None:
            if caps.foot_force == 'measured':
                self.out.publish_feet(stamp, sample.force, sample.torque)
            self.out.publish_imu(stamp, sample.imu_quat, sample.gyro, sample.accel)
            if sample.flags & FLAG_POSE:
                self.out.publish_pose(stamp, sample.pose[:3], sample.pose[3:])
        if self.feet is not None:
            if sample is not None and sample.flags & FLAG_IMU and \
                    not self.feet.orient(sample.imu_quat):
                self.stats['bad_imu_orientations'] += 1
            self.out.publish_feet(stamp, self.feet.forces(now, q, dq, tau), self.feet.torque)

    def _joints(self, read):
        """(q, dq, tau) of a read, in JOINT_NAMES order; a servo's hardware fault (its
        protocol's: fault_names) makes the driver go safe."""
        q, dq, tau = [], [], []
        alert = PROTOCOL_ERRORS[self.config.protocol]
        for s in self.servos:
            data, err = read[s.dxl_id]
            if err & alert and s.joint not in self.safety.hardware_faults:
                bits = self.bus.hardware_error(s.dxl_id, err)
                self._go_safe(self.safety.hardware_error(
                    s.joint, s.dxl_id, fault_names(self.config.protocol, bits)))
            angle, speed, effort = self.config.joint(s, data)
            q.append(angle)
            dq.append(speed)
            tau.append(effort)
        return q, dq, tau

    def _watchdog(self, now: float, q: List[float]) -> None:
        since = None if self._last_cmd is None else now - self._last_cmd
        want = self.safety.watchdog(since, self.torque_on)
        if want is False:
            self.stats['watchdog_trips'] += 1
            self.get_logger().warning(f'no command for {now - self._last_cmd:.2f} s: torque '
                                      'off')
            self._torque(False)
            self.publish_stats()        # a trip is on /diagnostics at once
        elif want is True:
            self.targets = list(q)
            self._torque(True)

    def _write_goals(self) -> None:
        goals = []
        for s, target in zip(self.servos, self.targets):
            lo, hi = self.limits[s.joint]
            goals.append((s.dxl_id, s.to_ticks(min(max(target, lo), hi))))  # limits first
        if not self.bus.write_goals(goals):
            self.stats['bus_write_errors'] += 1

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

    def publish_stats(self) -> None:
        st = DiagnosticStatus(name='dynamixel_driver', hardware_id=self.port_name)
        st.level = DiagnosticStatus.ERROR if self.faulted else DiagnosticStatus.OK
        st.message = self.faulted or 'ok'
        values = dict(self.stats)
        values.update(rejected_commands=self.filter.rejected_total,
                      clamped_joints=self.filter.clamped, torque_enabled=self.torque_on,
                      **{f'rejected_{k}': v for k, v in self.filter.rejected.items()},
                      **self.safety.values())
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
            # take the commands that came during the tick even when the next one is due
            # already (a slow bus must not starve the subscriptions, nor trip the watchdog)
            for _ in range(3 * len(LEGS)):
                executor.spin_once(timeout_sec=0.0)
        self.publish_stats()
        if rclpy.ok(context=self.context):
            wait_for_acks(self)   # the last tick reaches every subscriber before we exit

    def close(self) -> None:
        try:
            self.bus.release()          # an exchange an exception interrupted
            self._torque(False)
        finally:
            self.port.closePort()
            if self.board is not None:
                self.board.close()
        self.get_logger().info('stats: ' + ', '.join(f'{k}={v}' for k, v in
                                                     sorted(self.stats.items())))


def main(args=None) -> int:
    return run_node(DynamixelDriver, 'dynamixel_driver', args)


if __name__ == '__main__':
    raise SystemExit(main())
