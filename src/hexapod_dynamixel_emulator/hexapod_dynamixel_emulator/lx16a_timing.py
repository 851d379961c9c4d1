"""How long one tick's bus exchanges take on an LX-16A robot, against its emulator (lx16a.py):
the driver's Bus (hexapod_lx16a.bus) reading the 18 positions and one health item and
writing the 18 goals, as the driver's tick does, at the driver's default rate.

    python -m hexapod_dynamixel_emulator.lx16a_timing [--ticks 200] [--baud 0]

--baud 0: the emulator answers at once (a pty has no wire): the host's and the emulator's
time alone, the part a faster wire cannot cut. The default: the emulator holds each answer
for the request's and the answer's wire time at 115200 baud, so the time measured is that
of a real wire plus the hosts', without a USB adapter's round trips (docs/hardware.md adds
them). It starts the emulator (MuJoCo): run it under the simulation lock on a shared machine.
"""
from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import tempfile
import time
from typing import List, Sequence

from hexapod_lx16a import protocol as P
from hexapod_lx16a.bus import Bus, DEFAULT_RATE, tick_bytes
from hexapod_lx16a.config import load_config

from .links import wait_for_links


def time_ticks(ticks: int, baud: int, rate: float = DEFAULT_RATE) -> str:
    """The ticks' reads (positions and health) and their writes: median, p95, max (ms)."""
    import serial
    cfg = load_config()
    ids = [s.servo_id for s in cfg.ordered()]
    with tempfile.TemporaryDirectory() as d:
        link = f'{d}/lx16a'
        proc = subprocess.Popen([sys.executable, '-m', 'hexapod_dynamixel_emulator.lx16a',
                                 '--servo-link', link, '--baud', str(baud)],
                                stdout=subprocess.DEVNULL)
        try:
            if not wait_for_links([link], lambda: proc.poll() is None):
                raise SystemExit('lx16a_timing: the emulator did not start')
            port = serial.Serial(link, cfg.baudrate, timeout=0.002)
            bus = Bus(port, 0.02, cfg.baudrate)
            held = bus.positions(ids, retries=5)
            if None in held.values():
                raise SystemExit(f'lx16a_timing: servos not answering: {held}')
            goals = list(held.items())
            read_errors, exchanges = bus.read_errors, bus.exchanges
            times: List[float] = []
            bytes0 = bus.bytes
            for k in range(ticks):
                t = time.perf_counter()
                bus.positions(ids, retries=0)
                bus.health(ids[(k // 2) % len(ids)], (P.TEMP_READ, P.VIN_READ)[k % 2])
                bus.move(goals)
                times.append((time.perf_counter() - t) * 1e3)
                time.sleep(max(0.0, 1.0 / rate - (time.perf_counter() - t)))
            per_tick = (bus.bytes - bytes0) / ticks
            port.close()
        finally:
            proc.terminate()
            proc.wait()
    times.sort()
    wire = P.wire_seconds(tick_bytes(len(ids)), cfg.baudrate) * 1e3
    return (f'LX-16A x {len(ids)}, emulator wire {baud or "none"}: reads + writes a tick '
            f'median {statistics.median(times):.2f} ms, p95 {times[int(0.95 * len(times))]:.2f}'
            f' ms, max {times[-1]:.2f} ms; {per_tick:.0f} bytes a tick ({wire:.1f} ms at '
            f'{cfg.baudrate} baud); failed reads {bus.read_errors - read_errors}/'
            f'{bus.exchanges - exchanges}')


def main(argv: Sequence[str] = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    parser.add_argument('--ticks', type=int, default=200)
    parser.add_argument('--baud', type=int, action='append', default=None,
                        help='the emulated wire (repeatable; default: 0 and 115200)')
    a = parser.parse_args(argv)
    for baud in a.baud or [0, P.BAUDRATE]:
        print(time_ticks(a.ticks, baud), flush=True)
    return 0


if __name__ == '__main__':
    sys.exit(main())
