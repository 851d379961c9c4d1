"""Hardware emulator: 18 Dynamixel servos (X series on Protocol 2.0, or AX/MX on Protocol
1.0, as the servo config says) and the foot-force/IMU board on two virtual serial ports
(ptys), backed by the MuJoCo simulation of the config's robot, in real time.

    python -m hexapod_dynamixel_emulator.emulator --servo-link /tmp/hexapod/dxl \\
        --sensor-link /tmp/hexapod/board [--scene paper_blocks] [--servo-config phantomx]
        [faults...]

It is a package of its own, above the driver it emulates: it needs the simulator
(hexapod_sim_bridge's sim_core, MuJoCo); the driver, on a robot, does not. The real driver
opens the links (links.py) as serial ports and walks the simulated robot through the real
wire protocol. Protocol 2.0 servos answer PING, READ, WRITE, SYNC_READ and SYNC_WRITE at the
control-table addresses of hexapod_dynamixel.models (torque enable, hardware error status,
goal position, present current/velocity/position), with CRC checks and status packets.
Protocol 1.0 servos answer PING, READ, WRITE, SYNC_WRITE and (MX only) BULK_READ, with the
checksum, the status error byte's bits (a bad checksum answered with bit 4, a goal beyond
the range with bit 3, an overload with bit 5) and the model's units (an AX-12A: position
0-1023 over 300 deg, speed and load 10 bits and a direction bit). A robot without a sensor
board (capabilities) leaves the sensor link silent. Faults for tests: --corrupt-every N
(every Nth status packet gets a bad CRC or checksum), --drop-every N (every Nth is not
sent), --overload-id ID --overload-after S (that servo reports an overload and drops its
torque, as a real servo does). Faults of a robot being brought up (Faults below):
--missing-id ID (unplugged: it answers nothing, its joint is limp), --wrong-model ID:MODEL
(it is another model: its Model Number register), --reverse-id ID (mounted the other way:
it turns its joint opposite to the config's direction, about the same centre angle),
--temperature ID:C and --voltage V (from --faults-after S on; a servo at its own alarm
limits, models.py, sets its overheating or input voltage bit as a real one does, and drops
its torque when overheating, the Shutdown registers' default). --stand H holds the torso H m
above the floor, legs in the air: the robot on a bring-up stand.
"""
from __future__ import annotations

import argparse
import os
from pathlib import Path
import select
import signal
import struct
import sys
import time
from dataclasses import dataclass, replace
from typing import Callable, Dict, FrozenSet, List, Optional, Tuple

from hexapod_description.robot import JOINT_NAMES
from hexapod_dynamixel import protocol as P
from hexapod_dynamixel import protocol1 as P1
from hexapod_dynamixel.sensor_board import (FLAG_IMU, FLAG_POSE, frame, FrameParser, REQUEST,
                                            Sample, SAMPLE)
from hexapod_dynamixel.models import MODELS
from hexapod_dynamixel.units import load_servo_config, ServoConfig, ServoMap
import numpy as np

from hexapod_sim_bridge.sim_core import make_sim
from .links import check_link, open_link

FIRMWARE = 45           # the firmware version a PING (2.0) and its register answer
PHYSICS_CHUNK = 0.005   # s of physics per step of the emulator loop
NOMINAL_VOLTAGE, NOMINAL_TEMPERATURE = 12.0, 35.0    # V, deg C: a healthy servo's readings


@dataclass(frozen=True)
class Faults:
    """The bring-up faults a run injects (module docstring; the command line's options)."""

    missing: FrozenSet[int] = frozenset()
    wrong_model: Tuple[Tuple[int, int], ...] = ()    # (id, model number)
    reversed: FrozenSet[int] = frozenset()
    temperature: Tuple[Tuple[int, float], ...] = ()  # (id, deg C)
    voltage: float = NOMINAL_VOLTAGE
    after: float = 0.0          # s from the start until temperature and voltage apply

    @classmethod
    def from_args(cls, a) -> 'Faults':
        return cls(frozenset(a.missing_id), tuple(a.wrong_model), frozenset(a.reverse_id),
                   tuple(a.temperature), a.voltage, a.faults_after)

    def readings(self, dxl_id: int, elapsed: float) -> Tuple[float, float]:
        """(voltage, temperature) of a servo `elapsed` s after the start."""
        if elapsed < self.after:
            return NOMINAL_VOLTAGE, NOMINAL_TEMPERATURE
        return self.voltage, dict(self.temperature).get(dxl_id, NOMINAL_TEMPERATURE)


class ServoBus:
    """The 18 servos' control tables and their answers, in the config's protocol."""

    def __init__(self, config: ServoConfig, sim, args) -> None:
        self.config = config
        self.model = config.model
        self.p1 = config.protocol == 1.0
        self.sim = sim
        self.faults = Faults.from_args(args)
        # what each servo really is: the config's map, or the other way round (reversed)
        self.by_id: Dict[int, ServoMap] = {
            s.dxl_id: replace(s, direction=-s.direction) if s.dxl_id in self.faults.reversed
            else s for s in config.servos.values()}
        self.answering = set(self.by_id) - self.faults.missing
        self.numbers = {i: self.model.number for i in self.by_id}
        self.numbers.update(self.faults.wrong_model)
        self.index = {s.dxl_id: JOINT_NAMES.index(s.joint) for s in config.servos.values()}
        # by default the servos hold the standing keyframe (as if the robot had been set up
        # standing); --limp starts them torque-off, as servos power up
        self.torque = {i: 0 if args.limp or i not in self.answering else 1 for i in self.by_id}
        self.hw_error = {i: 0 for i in self.by_id}
        self.goal = {i: self.by_id[i].to_ticks(float(sim.targets[self.index[i]]))
                     for i in self.by_id}
        for i in self.by_id:
            sim.set_torque(self.index[i], not args.limp and i in self.answering)
        self.parser = P1.ServoParser() if self.p1 else P.Parser()
        self.args = args
        self.sent = 0
        self.t0 = time.monotonic()

    def _present(self, dxl_id: int) -> Tuple[int, int, int]:
        """(position ticks, speed units, effort units) of the simulated joint."""
        s = self.by_id[dxl_id]
        j = self.index[dxl_id]
        snap = self.sim.data
        q = float(snap.qpos[self.sim._qadr[j]])
        dq = float(snap.qvel[self.sim._vadr[j]])
        tau = float(snap.actuator_force[self.sim._act[j]])
        m = self.model
        ticks = int(round(m.centre + s.direction * (q - s.offset) * m.ticks_per_rad))
        if self.p1:     # a 10-bit (or 12-bit) register: the servo's range
            ticks = min(max(ticks, 0), m.max_tick)
        effort = max(-32768, min(32767, self.config.effort_units(s, tau)))
        return ticks, s.to_velocity_units(dq), effort

    def _register(self, dxl_id: int, addr: int, length: int) -> bytes:
        m = self.model
        table = bytearray(256)
        table[0:2] = struct.pack('<H', self.numbers[dxl_id])
        table[m.firmware_addr] = FIRMWARE
        table[m.torque_enable] = self.torque[dxl_id]
        if m.hardware_error >= 0:
            table[m.hardware_error] = self.hw_error[dxl_id]
        volts, celsius = self.faults.readings(dxl_id, time.monotonic() - self.t0)
        table[m.voltage_addr:m.voltage_addr + m.voltage_size] = int(round(volts * 10)).to_bytes(
            m.voltage_size, 'little')
        table[m.temperature_addr] = int(round(celsius))
        fmt = '<i' if m.goal_size == 4 else '<H'
        table[m.goal_position:m.goal_position + m.goal_size] = struct.pack(
            fmt, self.goal[dxl_id])
        table[m.read_addr:m.read_addr + m.read_size] = m.encode(*self._present(dxl_id))
        return bytes(table[addr:addr + length])

    def _write(self, dxl_id: int, addr: int, data: bytes) -> int:
        """A write into the control table; its result (the protocol's error code/bits)."""
        m = self.model
        if addr == m.torque_enable and len(data) == 1:
            if data[0] and self.hw_error[dxl_id]:
                # refused until rebooted (X series); an AX/MX keeps its alarm bit set
                return self.hw_error[dxl_id] if self.p1 else P.ERR_RESULT_FAIL
            self.torque[dxl_id] = 1 if data[0] else 0
            if self.torque[dxl_id]:     # torque on holds where the servo is
                self.goal[dxl_id] = self._present(dxl_id)[0]
            self.sim.set_torque(self.index[dxl_id], bool(self.torque[dxl_id]))
            return 0
        if addr == m.goal_position and len(data) == m.goal_size:
            ticks = struct.unpack('<i' if m.goal_size == 4 else '<H', data)[0]
            if not 0 <= ticks <= m.max_tick:
                return P1.ERR_RANGE if self.p1 else P.ERR_DATA_LIMIT
            self.goal[dxl_id] = ticks
            return 0
        return P1.ERR_RANGE if self.p1 else P.ERR_ACCESS

    def _error_byte(self, dxl_id: int, result: int = 0) -> int:
        if self.p1:     # Protocol 1.0: the fault bits themselves, and the instruction's
            volts = self.faults.readings(dxl_id, time.monotonic() - self.t0)[0]
            lo, hi = self.model.alarm_voltage
            low_high = P1.ERR_INPUT_VOLTAGE if not lo <= volts <= hi else 0
            return self.hw_error[dxl_id] | result | low_high
        return result | (P.ERR_ALERT if self.hw_error[dxl_id] else 0)

    def _status(self, fd: int, dxl_id: int, result: int = 0, params: bytes = b'') -> None:
        build = P1.status if self.p1 else P.status
        self._send(fd, build(dxl_id, self._error_byte(dxl_id, result), params))

    def _send(self, fd: int, pkt: bytes) -> None:
        self.sent += 1
        if self.args.drop_every and self.sent % self.args.drop_every == 0:
            return
        if self.args.corrupt_every and self.sent % self.args.corrupt_every == 0:
            pkt = pkt[:-1] + bytes([pkt[-1] ^ 0xFF])
        os.write(fd, pkt)

    def handle(self, fd: int, data: bytes) -> None:
        for pkt in self.parser.feed(data):
            if self.p1:
                self._handle1(fd, pkt)
            else:
                self._handle2(fd, pkt)

    def _handle2(self, fd: int, pkt) -> None:
        """One Protocol 2.0 instruction packet."""
        known = pkt.dxl_id in self.answering
        if pkt.inst == P.PING and known:
            self._status(fd, pkt.dxl_id, 0, struct.pack('<HB', self.numbers[pkt.dxl_id],
                                                        FIRMWARE))
        elif pkt.inst == P.READ and known and len(pkt.params) == 4:
            addr, n = P.u16(pkt.params), P.u16(pkt.params, 2)
            self._status(fd, pkt.dxl_id, 0, self._register(pkt.dxl_id, addr, n))
        elif pkt.inst == P.WRITE and known and len(pkt.params) >= 3:
            self._status(fd, pkt.dxl_id, self._write(pkt.dxl_id, P.u16(pkt.params),
                                                     pkt.params[2:]))
        elif pkt.inst == P.SYNC_READ and pkt.dxl_id == P.BROADCAST_ID:
            addr, n, items = P.parse_sync(pkt.params, write=False)
            for dxl_id, _ in items:
                if dxl_id in self.answering:
                    self._status(fd, dxl_id, 0, self._register(dxl_id, addr, n))
        elif pkt.inst == P.SYNC_WRITE and pkt.dxl_id == P.BROADCAST_ID:
            addr, n, items = P.parse_sync(pkt.params, write=True)
            for dxl_id, d in items:
                if dxl_id in self.answering:
                    self._write(dxl_id, addr, d)

    def _handle1(self, fd: int, pkt: P1.Packet) -> None:
        """One Protocol 1.0 instruction packet (e-Manual Protocol 1.0: a broadcast gets no
        status; a bad checksum or an unknown instruction is answered with its error bit)."""
        i, known = pkt.dxl_id, pkt.dxl_id in self.answering
        if not pkt.checksum_ok or (known and pkt.inst not in (P1.PING, P1.READ, P1.WRITE)):
            if known:
                self._status(fd, i, P1.ERR_CHECKSUM if not pkt.checksum_ok
                             else P1.ERR_INSTRUCTION)
        elif pkt.inst == P1.PING and known:
            self._status(fd, i)
        elif pkt.inst == P1.READ and known and len(pkt.params) == 2:
            self._status(fd, i, 0, self._register(i, pkt.params[0], pkt.params[1]))
        elif pkt.inst == P1.WRITE and known and len(pkt.params) >= 2:
            self._status(fd, i, self._write(i, pkt.params[0], pkt.params[1:]))
        elif pkt.inst == P1.SYNC_WRITE and i == P1.BROADCAST_ID:
            addr, _, items = P1.parse_sync_write(pkt.params)
            for dxl_id, d in items:
                if dxl_id in self.answering:
                    self._write(dxl_id, addr, d)
        elif pkt.inst == P1.BULK_READ and i == P1.BROADCAST_ID and self.model.bulk_read:
            for dxl_id, addr, n in P1.parse_bulk_read(pkt.params):
                if dxl_id in self.answering:
                    self._status(fd, dxl_id, 0, self._register(dxl_id, addr, n))

    def _shutdown(self, dxl_id: int, bit1: int, bit2: int) -> None:
        """A fault the servo switches its torque off for (the Shutdown / Alarm Shutdown
        registers' default: overload, overheating): its bit of the protocol, Protocol 1.0's
        error byte or Hardware Error Status (2.0)."""
        self.hw_error[dxl_id] |= bit1 if self.p1 else 1 << bit2
        self.torque[dxl_id] = 0
        self.sim.set_torque(self.index[dxl_id], False)

    def apply(self) -> None:
        """Servo goals -> the simulation's targets; injected overload, overheating."""
        a = self.args
        elapsed = time.monotonic() - self.t0
        if a.overload_id in self.hw_error and not self.hw_error[a.overload_id] and \
                elapsed >= a.overload_after:
            self._shutdown(a.overload_id, P1.ERR_OVERLOAD, P.HW_OVERLOAD)
        for i, _ in self.faults.temperature:
            if i in self.hw_error and not self.hw_error[i] and \
                    self.faults.readings(i, elapsed)[1] >= self.model.max_temperature:
                self._shutdown(i, P1.ERR_OVERHEATING, P.HW_OVERHEATING)
        targets = {}
        for i, s in self.by_id.items():
            if self.torque[i]:
                targets[s.joint] = s.to_angle(self.goal[i])
        self.sim.set_targets(targets)


class Stand:
    """The bring-up stand (--stand): the torso held `height` m above the floor, level, the
    legs in the air. The stand carries the robot's weight: an upward force on the torso of
    the whole robot's weight (MuJoCo's xfrc_applied, the torso's subtree mass times g; the
    legs then hold their own weight, as on a real stand, not weightless as in a fall); and
    after every physics chunk the torso is put back where it was, at rest (the free joint:
    qpos 0-6, qvel 0-5), against the drift the legs' moves give it."""

    def __init__(self, sim, height: float) -> None:
        if not 0 < height < 10:
            raise SystemExit(f'emulator: --stand {height}: a height in m, 0 < H < 10')
        self.sim = sim
        base = sim.model.body('base_link').id
        self.base = base
        self.weight = float(sim.model.body_subtreemass[base] * -sim.model.opt.gravity[2])
        self.pose = sim.data.qpos[:7].copy()
        self.pose[2] = height
        self.hold()

    def hold(self) -> None:
        d = self.sim.data
        d.qpos[:7] = self.pose
        d.qvel[:6] = 0.0
        d.xfrc_applied[self.base, 2] = self.weight     # a reset of the sim zeroes it


def sensor_sample(sim) -> bytes:
    s = sim.snapshot()
    pose = np.concatenate([s.base_position, s.base_quat])
    return Sample(int(s.time * 1e6), FLAG_IMU | FLAG_POSE, s.foot_force, s.foot_torque,
                  s.imu_quat, s.imu_gyro, s.imu_accel, pose).encode()


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument('--servo-link', required=True, type=Path)
    parser.add_argument('--sensor-link', required=True, type=Path,
                        help='made even for a robot without a board (left silent then)')
    parser.add_argument('--scene', default='flat')
    parser.add_argument('--servo-config', default='',
                        help='servos.yaml or a packaged name, phantomx (default: packaged)')
    parser.add_argument('--robot-file', default='',
                        help="robot file or name (default: the servo config's robot)")
    parser.add_argument('--limp', action='store_true', help='servos start torque-off')
    parser.add_argument('--corrupt-every', type=int, default=0)
    parser.add_argument('--drop-every', type=int, default=0)
    parser.add_argument('--overload-id', type=int, default=-1)
    parser.add_argument('--overload-after', type=float, default=0.0)
    _fault_options(parser)
    return parser


def _id_value(kind):
    """An argparse type: ID:VALUE, the value of `kind` (float, or a model name)."""
    def parse(text: str):
        dxl_id, _, value = text.partition(':')
        try:
            if kind is str:
                if value not in MODELS:
                    raise ValueError(f'unknown model {value!r}; known: {", ".join(MODELS)}')
                return int(dxl_id), MODELS[value].number
            return int(dxl_id), kind(value)
        except ValueError as e:
            raise argparse.ArgumentTypeError(f'{text!r}: ID:VALUE expected ({e})') from None
    return parse


def _fault_options(parser: argparse.ArgumentParser) -> None:
    """The bring-up faults (Faults, module docstring)."""
    f = parser.add_argument_group('bring-up faults')
    f.add_argument('--missing-id', type=int, action='append', default=[], metavar='ID',
                   help='a servo that does not answer (unplugged, limp); repeatable')
    f.add_argument('--wrong-model', type=_id_value(str), action='append', default=[],
                   metavar='ID:MODEL', help='a servo of another model, e.g. 5:ax18a')
    f.add_argument('--reverse-id', type=int, action='append', default=[], metavar='ID',
                   help="a servo mounted the other way round from the config's direction")
    f.add_argument('--temperature', type=_id_value(float), action='append', default=[],
                   metavar='ID:C', help='a servo at this temperature (deg C), e.g. 3:75')
    f.add_argument('--voltage', type=float, default=NOMINAL_VOLTAGE,
                   help='the supply every servo reads (V, default %(default)s)')
    f.add_argument('--faults-after', type=float, default=0.0, metavar='S',
                   help='--temperature and --voltage from S s on (before: nominal)')
    f.add_argument('--stand', type=float, default=0.0, metavar='H',
                   help='the torso held H m above the floor, legs in the air (0: standing)')


def main(argv: List[str] = None) -> int:
    args = _parser().parse_args(argv)
    config = load_servo_config(args.servo_config)
    sim = make_sim(args.scene, PHYSICS_CHUNK,
                   robot_path=args.robot_file or config.robot or None)
    bus = ServoBus(config, sim, args)
    stand = Stand(sim, args.stand) if args.stand else None
    caps = config.capabilities
    board = caps.foot_force == 'measured' or caps.imu or caps.body_pose
    for link in (args.servo_link, args.sensor_link):
        check_link(link)
    servo_fd, servo_tty = open_link(args.servo_link)
    sensor_fd, sensor_tty = open_link(args.sensor_link)
    frames = FrameParser()
    stop: List[bool] = []
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, lambda *_: stop.append(True))
    from hexapod_interface.ros_interface import die_with_parent
    die_with_parent()       # SIGTERM when the orchestrator that started it dies
    print(f'emulating {len(config.servos)} {config.model.name} servos (Protocol '
          f'{config.protocol:g}) on {args.servo_link} and '
          f'{"the sensor board" if board else "no sensor board (silent)"} on '
          f'{args.sensor_link}, scene {args.scene}{", on a stand" if stand else ""}',
          flush=True)
    lag_resets = _serve(bus, sim, servo_fd, sensor_fd if board else -1, frames, stop,
                        stand.hold if stand else None)
    for link, name in ((args.servo_link, servo_tty), (args.sensor_link, sensor_tty)):
        if link.is_symlink() and os.readlink(link) == name:
            link.unlink()       # ours, still: removed (a link made since is someone else's)
    print(f'emulator: stopped at sim time {sim.time:.2f} s (checksum errors seen '
          f'{bus.parser.dropped}, sensor frames dropped {frames.dropped}, lag resets '
          f'{lag_resets})', flush=True)
    return 0


def _serve(bus: ServoBus, sim, servo_fd: int, sensor_fd: int, frames: FrameParser,
           stop: List[bool], hold: Optional[Callable[[], None]] = None) -> int:
    """Answer both links and step the physics in real time until `stop`; the times it fell
    so far behind (a busy machine) that it did not race to catch up."""
    next_step = time.monotonic()
    lag_resets = 0
    while not stop:
        timeout = max(0.0, next_step - time.monotonic())
        try:
            ready, _, _ = select.select([fd for fd in (servo_fd, sensor_fd) if fd >= 0],
                                        [], [], timeout)
        except InterruptedError:
            continue
        for fd in ready:
            try:
                data = os.read(fd, 4096)
            except OSError:
                continue
            if fd == servo_fd:
                bus.handle(fd, data)
            else:
                for f in frames.feed(data):
                    if f.ftype == REQUEST:
                        os.write(fd, frame(SAMPLE, f.seq, sensor_sample(sim)))
        now = time.monotonic()
        if now >= next_step:
            bus.apply()
            sim.advance()
            if hold is not None:
                hold()
            next_step += PHYSICS_CHUNK
            if now - next_step > 0.5:      # far behind (machine busy): do not race to catch up
                next_step = now
                lag_resets += 1
    return lag_resets


if __name__ == '__main__':
    sys.exit(main())
