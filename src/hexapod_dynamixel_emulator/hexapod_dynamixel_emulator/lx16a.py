"""Hardware emulator of an LX-16A robot: 18 Hiwonder LX-16A bus servos on one virtual serial
port (a pty), backed by the MuJoCo simulation of the servo config's robot, in real time.

    python -m hexapod_dynamixel_emulator.lx16a --servo-link /tmp/hexapod/lx16a
        [--scene flat] [--servo-config servos.yaml] [--baud 0] [faults...]

Here, beside the Dynamixel emulator, rather than in a package of its own: it is that
emulator's loop (emulator._serve: the pty answered between physics chunks of 5 ms), its
links (links.py) and its bring-up stand, with another bus; the driver's package
(hexapod_lx16a) stays free of MuJoCo. The servos answer the protocol of
hexapod_lx16a.protocol: MOVE_TIME_WRITE (the goal reached over its time: a linear ramp of
the joint's target, as the servo's own interpolation), LOAD_OR_UNLOAD_WRITE, and the reads
POS_READ, TEMP_READ, VIN_READ, LOAD_OR_UNLOAD_READ, ID_READ (to 254 too, answered when one
servo is on the bus alone), ID_WRITE (one servo), ANGLE_OFFSET_READ (0: the config's offset
is the whole calibration); a packet with a bad checksum is ignored and nothing answers a
broadcast, as on a real bus. A MOVE_TIME_WRITE to an unloaded servo loads it (the cautious
reading of the protocol: a driver must not move a servo it switched off). Positions come
from the simulated joints through the config's map (a servo pushed past its range reads
beyond 0-1000, as the signed POS_READ does).

The wire: by default each answer leaves when the request and the answer would have crossed
a real wire at the config's baud rate (bytes x 10 / baud, the bus a shared resource, so an
answer waits for writes still on the wire); --baud 0 answers at once (a pty's speed: the
host's and the emulator's time alone). --reply-delay S adds a servo's turnaround to every
answer. --echo returns every byte the host sends, as a one-wire bus without a direction
buffer does. Faults: --missing-id ID (no answer, joint limp), --reverse-id ID (mounted the
other way from the config's direction), --temperature ID:C and --voltage V (from
--faults-after S on; the supply is 7.4 V, a 2S LiPo, before), --corrupt-every N (every Nth
answer's checksum spoiled), --drop-every N (every Nth answer not sent), --limp (servos
start unloaded), --stand H (the torso held H m up, legs in the air).
"""
from __future__ import annotations

import argparse
from dataclasses import replace
import os
from pathlib import Path
import signal
import struct
import sys
import time
from typing import Dict, List

from hexapod_description.robot import JOINT_NAMES
from hexapod_dynamixel.sensor_board import FrameParser
from hexapod_lx16a import protocol as P
from hexapod_lx16a.config import load_config, Lx16aConfig, Servo, UNITS_PER_RAD

from hexapod_sim_bridge.sim_core import make_sim
from .emulator import _id_value, _serve, NOMINAL_TEMPERATURE, PHYSICS_CHUNK, Stand
from .links import check_link, open_link

NOMINAL_VOLTAGE = 7.4       # V: a 2S LiPo, the LX-16A's nominal supply


class Lx16aBus:
    """The 18 servos' state and their answers (module docstring)."""

    def __init__(self, config: Lx16aConfig, sim, args) -> None:
        self.config, self.sim, self.args = config, sim, args
        self.by_id: Dict[int, Servo] = {
            s.servo_id: replace(s, direction=-s.direction) if s.servo_id in args.reverse_id
            else s for s in config.servos.values()}
        self.index = {i: JOINT_NAMES.index(s.joint) for i, s in self.by_id.items()}
        self.answering = set(self.by_id) - set(args.missing_id)
        self.loaded = {i: not args.limp and i in self.answering for i in self.by_id}
        start = {i: self.by_id[i].to_position(float(sim.targets[self.index[i]]))
                 for i in self.by_id}
        self.ramp = {i: (start[i], start[i], 0.0, 0.0) for i in self.by_id}  # from, to, t0, T
        for i in self.by_id:
            sim.set_torque(self.index[i], self.loaded[i])
        self.parser = P.Parser()
        self.sent = 0
        self.wire_free = 0.0        # monotonic time the wire is free again
        self.t0 = time.monotonic()

    def present(self, servo_id: int) -> int:
        """The simulated joint as a POS_READ: signed 16 bits, not clipped to 0-1000."""
        s = self.by_id[servo_id]
        q = float(self.sim.data.qpos[self.sim._qadr[self.index[servo_id]]])
        p = round(P.CENTRE + s.direction * (q - s.offset) * UNITS_PER_RAD)
        return int(min(max(p, -32768), 32767))

    def goal(self, servo_id: int, now: float) -> float:
        """The servo's set point now: its ramp from the last goal to the new one."""
        a, b, t0, duration = self.ramp[servo_id]
        if duration <= 0 or now >= t0 + duration:
            return b
        return a + (b - a) * (now - t0) / duration

    def _value(self, servo_id: int, cmd: int) -> int:
        elapsed = time.monotonic() - self.t0
        late = elapsed >= self.args.faults_after
        if cmd == P.POS_READ:
            return self.present(servo_id)
        if cmd == P.TEMP_READ:
            hot = dict(self.args.temperature).get(servo_id) if late else None
            return int(round(NOMINAL_TEMPERATURE if hot is None else hot))
        if cmd == P.VIN_READ:
            return int(round(1000 * (self.args.voltage if late else NOMINAL_VOLTAGE)))
        if cmd == P.ID_READ:
            return servo_id
        if cmd == P.LOAD_OR_UNLOAD_READ:
            return int(self.loaded[servo_id])
        return 0        # ANGLE_OFFSET_READ

    def _wire(self, n_bytes: int) -> float:
        return P.wire_seconds(n_bytes, self.args.baud) if self.args.baud else 0.0

    def _answer(self, fd: int, servo_id: int, cmd: int, request_bytes: int) -> None:
        """The answer, once the request and it would have crossed the wire."""
        pkt_out = P.answer(servo_id, cmd, self._value(servo_id, cmd))
        now = time.monotonic()
        due = max(now, self.wire_free) + self._wire(request_bytes) + self.args.reply_delay + \
            self._wire(len(pkt_out))
        self.wire_free = due
        if due > now:
            time.sleep(due - now)
        self.sent += 1
        a = self.args
        if a.drop_every and self.sent % a.drop_every == 0:
            return
        if a.corrupt_every and self.sent % a.corrupt_every == 0:
            pkt_out = pkt_out[:-1] + bytes([pkt_out[-1] ^ 0xFF])
        os.write(fd, pkt_out)

    def handle(self, fd: int, data: bytes) -> None:
        if self.args.echo:
            os.write(fd, data)
        for pkt in self.parser.feed(data):
            size = len(pkt.params) + 6
            targets = self.answering if pkt.servo_id == P.BROADCAST_ID else \
                {pkt.servo_id} & self.answering
            if pkt.cmd in P.READS and not pkt.params:
                if pkt.servo_id in self.answering:
                    self._answer(fd, pkt.servo_id, pkt.cmd, size)
                elif pkt.cmd == P.ID_READ and len(targets) == 1:   # the one servo there
                    self._answer(fd, next(iter(targets)), pkt.cmd, size)
                continue
            self.wire_free = max(time.monotonic(), self.wire_free) + self._wire(size)
            if pkt.cmd == P.MOVE_TIME_WRITE and len(pkt.params) == 4:
                position, ms = struct.unpack('<HH', pkt.params)
                if position <= P.POSITION_MAX and ms <= P.MAX_MOVE_TIME_MS:
                    for i in targets:
                        now = time.monotonic()
                        self.ramp[i] = (self.goal(i, now), position, now, ms / 1000.0)
                        self._load(i, True)
            elif pkt.cmd == P.LOAD_OR_UNLOAD_WRITE and len(pkt.params) == 1:
                for i in targets:
                    self._load(i, bool(pkt.params[0]))
            elif pkt.cmd == P.ID_WRITE and len(pkt.params) == 1 and len(targets) == 1 and \
                    pkt.params[0] <= P.MAX_ID and pkt.params[0] not in self.by_id:
                self._rename(next(iter(targets)), pkt.params[0])

    def _rename(self, old: int, new: int) -> None:
        """ID_WRITE: the servo answers to `new` from now on."""
        for table in (self.by_id, self.index, self.loaded, self.ramp):
            table[new] = table.pop(old)
        self.answering = (self.answering - {old}) | {new}

    def _load(self, servo_id: int, on: bool) -> None:
        self.loaded[servo_id] = on
        self.sim.set_torque(self.index[servo_id], on)

    def apply(self) -> None:
        """The loaded servos' set points -> the simulation's targets."""
        now = time.monotonic()
        self.sim.set_targets({self.by_id[i].joint: self.by_id[i].to_angle(self.goal(i, now))
                              for i, on in self.loaded.items() if on})


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument('--servo-link', required=True, type=Path)
    p.add_argument('--scene', default='flat')
    p.add_argument('--servo-config', default='', help='servos YAML (default: packaged)')
    p.add_argument('--robot-file', default='',
                   help="robot file or name (default: the servo config's robot)")
    p.add_argument('--baud', type=int, default=None,
                   help="the wire's baud rate (default: the config's); 0: no wire time")
    p.add_argument('--reply-delay', type=float, default=0.0, metavar='S')
    p.add_argument('--echo', action='store_true', help='echo the host\'s bytes back')
    p.add_argument('--limp', action='store_true', help='servos start unloaded')
    p.add_argument('--corrupt-every', type=int, default=0)
    p.add_argument('--drop-every', type=int, default=0)
    p.add_argument('--missing-id', type=int, action='append', default=[], metavar='ID',
                   help='a servo that does not answer (repeatable; all but one: one servo '
                   'alone on the bus, to set its id)')
    p.add_argument('--reverse-id', type=int, action='append', default=[], metavar='ID')
    p.add_argument('--temperature', type=_id_value(float), action='append', default=[],
                   metavar='ID:C')
    p.add_argument('--voltage', type=float, default=NOMINAL_VOLTAGE)
    p.add_argument('--faults-after', type=float, default=0.0, metavar='S')
    p.add_argument('--stand', type=float, default=0.0, metavar='H')
    return p


def main(argv: List[str] = None) -> int:
    args = _parser().parse_args(argv)
    config = load_config(args.servo_config)
    if args.baud is None:
        args.baud = config.baudrate
    if args.baud < 0 or args.reply_delay < 0:
        raise SystemExit('emulator: --baud and --reply-delay must be >= 0')
    sim = make_sim(args.scene, PHYSICS_CHUNK,
                   robot_path=args.robot_file or config.robot or None)
    bus = Lx16aBus(config, sim, args)
    stand = Stand(sim, args.stand) if args.stand else None
    check_link(args.servo_link)
    fd, name = open_link(args.servo_link)
    stop: List[bool] = []
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, lambda *_: stop.append(True))
    from hexapod_interface.ros_interface import die_with_parent
    die_with_parent()       # SIGTERM when the orchestrator that started it dies
    print(f'emulating {len(config.servos)} LX-16A servos on {args.servo_link} '
          f'({"wire at " + str(args.baud) + " baud" if args.baud else "no wire time"}), '
          f'scene {args.scene}{", on a stand" if stand else ""}', flush=True)
    lag_resets = _serve(bus, sim, fd, -1, FrameParser(), stop, stand.hold if stand else None)
    if args.servo_link.is_symlink() and os.readlink(args.servo_link) == name:
        args.servo_link.unlink()
    print(f'emulator: stopped at sim time {sim.time:.2f} s (checksum errors seen '
          f'{bus.parser.checksum_errors}, lag resets {lag_resets})', flush=True)
    return 0


if __name__ == '__main__':
    sys.exit(main())
