"""The driver's side of an LX-16A bus: reads one servo at a time, writes in one burst; no
ROS. `port` is a pyserial Serial (or anything with write, read, in_waiting and
reset_input_buffer), opened with a short read timeout.

A read is a request and the servo's answer (protocol.py); the answer is taken only with the
servo's ID, the command and the parameters' size of an answer, so the host's own request
echoed back (a one-wire bus without a direction buffer hears itself; a BusLinker board does
not) and the echoes of writes are ignored. No answer within `timeout` s, or one whose
checksum fails: the read failed (counted), the input is cleared before the next request
(a late answer must not be taken for the next servo's). The bus has no SYNC or BULK command:
a tick is one POS_READ per servo and one MOVE_TIME_WRITE per servo, the writes sent as one
burst (no servo answers a write).

A tick's bytes for n servos (tick_bytes): n POS_READs (6 out, 8 back), n MOVE_TIME_WRITEs
(10 each) and one health read (TEMP_READ 6 + 7 or VIN_READ 6 + 8: 14 at most), so

    B(n) = 14 n + 10 n + 14,   B(18) = 446 bytes = 38.7 ms at 115200 baud (B x 10 / baud)

and each of the n + 1 reads also waits for a round trip it cannot overlap (a USB adapter's,
about 1 ms with an FTDI latency timer at 1 ms; the servo's turnaround), and the host's own
time (5 ms a tick measured against the emulator: docs/hardware.md, LX-16A robot). At 20 Hz
(50 ms) that leaves (50 - 38.7 - 5) / 19 = 0.3 ms a round trip: a host UART perhaps, a USB
adapter not. DEFAULT_RATE, 12.5 Hz (80 ms), leaves 1.9 ms a round trip: a USB adapter fits,
with room for a busy host; 15 Hz (1.2 ms) would be at the edge.
"""
from __future__ import annotations

import time
from typing import Dict, Optional, Sequence, Tuple

from . import protocol as P

DEFAULT_RATE = 12.5     # Hz: the driver's control_rate (module docstring)
READ_BYTES = 6 + 8      # a POS_READ and its answer
WRITE_BYTES = 10        # a MOVE_TIME_WRITE
HEALTH_BYTES = 6 + 8    # the longer health read (VIN_READ) and its answer


def tick_bytes(n_servos: int) -> int:
    """Bytes on the wire in one tick of n servos (module docstring)."""
    return n_servos * (READ_BYTES + WRITE_BYTES) + HEALTH_BYTES


def tick_budget(rate: float, n_servos: int, baudrate: int = P.BAUDRATE) -> float:
    """What a tick at `rate` leaves for each read's round trip (s) once its bytes crossed
    the wire: (1 / rate - B(n) x 10 / baud) / (n + 1); negative: the bytes alone overrun."""
    if not rate > 0 or n_servos < 1:
        raise ValueError(f'rate {rate!r} Hz > 0 and n_servos {n_servos!r} >= 1 expected')
    return (1.0 / rate - P.wire_seconds(tick_bytes(n_servos), baudrate)) / (n_servos + 1)


class Bus:

    def __init__(self, port, timeout: float = 0.02, baudrate: int = P.BAUDRATE) -> None:
        if not timeout > 0 or not baudrate > 0:
            raise ValueError(f'bus timeout {timeout!r} s and baudrate {baudrate!r}: > 0')
        self.port = port
        self.timeout = timeout
        self.baudrate = baudrate
        self.busy_until = 0.0   # monotonic time the bytes written so far are out
        self.parser = P.Parser()
        self.read_errors = 0
        self.exchanges = 0
        self.bytes = 0          # bytes on the wire, both ways (echoes not counted)
        self._dirty = False     # a read failed: clear the input first

    def read(self, servo_id: int, cmd: int) -> Optional[int]:
        """One servo's answer to the read `cmd` (its value), None if none came in time. An
        ID_READ to 254 takes any servo's answer (the one servo on the bus)."""
        if self._dirty:
            self.port.reset_input_buffer()
            self.parser.reset()
            self._dirty = False
        request = P.read_request(servo_id, cmd)
        self._write(request)
        self.exchanges += 1
        deadline = self.busy_until + P.wire_seconds(P.answer_length(cmd), self.baudrate) + \
            self.timeout
        while True:
            data = self.port.read(max(1, self.port.in_waiting))
            for pkt in self.parser.feed(data):
                mine = pkt.servo_id == servo_id or servo_id == P.BROADCAST_ID
                value = pkt.value() if mine and pkt.cmd == cmd else None
                if value is not None:
                    self.bytes += P.answer_length(cmd)
                    return value
            if time.monotonic() >= deadline:
                break
        self.read_errors += 1
        self._dirty = True
        return None

    def positions(self, ids: Sequence[int], retries: int = 1) -> Dict[int, Optional[int]]:
        """Every servo's POS_READ (each failed one tried `retries` more times)."""
        out = {}
        for i in ids:
            value = None
            for _ in range(1 + retries):
                value = self.read(i, P.POS_READ)
                if value is not None:
                    break
            out[i] = value
        return out

    def health(self, servo_id: int, which: int) -> Optional[float]:
        """One servo's temperature (which = TEMP_READ: deg C) or voltage (VIN_READ: V)."""
        value = self.read(servo_id, which)
        if value is None:
            return None
        return value / 1000.0 if which == P.VIN_READ else float(value)

    def move(self, goals: Sequence[Tuple[int, int]], time_ms: int = 0) -> None:
        """MOVE_TIME_WRITE (id, position) for each, in one write."""
        self._write(b''.join(P.move_time_write(i, p, time_ms) for i, p in goals))

    def load(self, ids: Sequence[int], on: bool) -> None:
        """Torque on or off (LOAD_OR_UNLOAD_WRITE) for each servo, in one write."""
        self._write(b''.join(P.load_or_unload(i, on) for i in ids))

    def set_id(self, servo_id: int, new_id: int) -> None:
        """ID_WRITE (to 254: the one servo on the bus)."""
        self._write(P.id_write(servo_id, new_id))

    def _write(self, data: bytes) -> None:
        self.port.write(data)
        self.bytes += len(data)
        self.busy_until = max(time.monotonic(), self.busy_until) + P.wire_seconds(
            len(data), self.baudrate)
