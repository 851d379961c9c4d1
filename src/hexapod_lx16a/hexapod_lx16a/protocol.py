"""The Hiwonder (LewanSoul) LX-16A bus servo protocol, both directions; no serial port, no
ROS ("LX-16A Bus Servo Communication Protocol"; the command numbers as in Hiwonder's
LobotServoController sources and pylx16a 1.1.1).

Half-duplex TTL UART, 115200 baud 8N1. One packet, host to servo and servo to host alike:

    0x55 0x55 ID LEN CMD PARAM_1 ... PARAM_N CHECKSUM
    LEN = N + 3,   CHECKSUM = ~(ID + LEN + CMD + PARAM_1 + ... + PARAM_N) & 0xFF

so a packet is LEN + 3 bytes. ID 0-253 a servo, 254 every servo (a write only: nobody
answers a broadcast). A read command is sent with no parameters; the servo answers with the
same ID and CMD and the value as parameters (little-endian). Writes get no answer, and no
error is ever reported: a bad checksum is ignored by the servo, so the host knows a write
failed only by what it reads afterwards.

The commands the driver uses: MOVE_TIME_WRITE (position 0-1000 over 0-240 deg, 500 the
centre, and the time in ms the servo takes to get there, 0-30000), LOAD_OR_UNLOAD_WRITE
(0: unload, the motor free, torque off; 1: load; LOAD_OR_UNLOAD_READ reads it back),
POS_READ (a signed 16-bit position: it can leave 0-1000 slightly when pushed beyond the
range), TEMP_READ (deg C), VIN_READ (mV),
ID_READ (sent to 254, the broadcast, it is answered by the one servo on the bus: how an
unknown servo's id is found, connected alone), ID_WRITE (a new id, kept across power-offs),
ANGLE_OFFSET_READ (signed, -125..125 of 0.24 deg each). Wire time of a packet:
len x 10 bits / baud (8N1: a start and a stop bit a byte).
"""
from __future__ import annotations

from dataclasses import dataclass
import struct
from typing import Dict, List, Optional

HEADER = b'\x55\x55'
BAUDRATE = 115200
BROADCAST_ID = 254
MAX_ID = 253
POSITION_MAX = 1000         # position units over ...
RANGE_DEG = 240.0           # ... this many degrees
CENTRE = 500
MAX_MOVE_TIME_MS = 30000
OFFSET_DEG_PER_UNIT = 0.24  # ANGLE_OFFSET_READ
MAX_LENGTH = 7              # the longest LEN of the protocol's commands (MOVE_TIME_WRITE's)

MOVE_TIME_WRITE = 1
ID_WRITE = 13
ID_READ = 14
ANGLE_OFFSET_READ = 19
TEMP_READ = 26
VIN_READ = 27
POS_READ = 28
LOAD_OR_UNLOAD_WRITE = 31
LOAD_OR_UNLOAD_READ = 32

# a read command -> the struct format of its answer's parameters
READS: Dict[int, str] = {ID_READ: '<B', ANGLE_OFFSET_READ: '<b', TEMP_READ: '<B',
                         VIN_READ: '<H', POS_READ: '<h', LOAD_OR_UNLOAD_READ: '<B'}
WRITES: Dict[int, int] = {MOVE_TIME_WRITE: 4, ID_WRITE: 1, LOAD_OR_UNLOAD_WRITE: 1}  # params


def checksum(servo_id: int, length: int, cmd: int, params: bytes = b'') -> int:
    """~(ID + LEN + CMD + sum(params)) & 0xFF."""
    return ~(servo_id + length + cmd + sum(params)) & 0xFF


def encode(servo_id: int, cmd: int, params: bytes = b'') -> bytes:
    """One packet (module docstring). ValueError for an ID outside 0-254, a command outside
    0-255 or more parameters than LEN's byte holds."""
    if not 0 <= servo_id <= BROADCAST_ID:
        raise ValueError(f'servo id {servo_id}: 0-{MAX_ID}, or {BROADCAST_ID} (broadcast)')
    if not 0 <= cmd <= 0xFF:
        raise ValueError(f'command {cmd}: a byte')
    length = len(params) + 3
    if length > 0xFF:
        raise ValueError(f'{len(params)} parameters: at most {0xFF - 3}')
    return HEADER + bytes([servo_id, length, cmd]) + bytes(params) + bytes(
        [checksum(servo_id, length, cmd, params)])


def wire_seconds(n_bytes: int, baudrate: int = BAUDRATE) -> float:
    """n bytes on the wire, 8N1: n x 10 / baud seconds."""
    return n_bytes * 10.0 / baudrate


def move_time_write(servo_id: int, position: int, time_ms: int = 0) -> bytes:
    """Go to `position` (0-1000) in `time_ms` ms (0: as fast as it can)."""
    if not 0 <= position <= POSITION_MAX:
        raise ValueError(f'position {position}: 0-{POSITION_MAX}')
    if not 0 <= time_ms <= MAX_MOVE_TIME_MS:
        raise ValueError(f'move time {time_ms} ms: 0-{MAX_MOVE_TIME_MS}')
    return encode(servo_id, MOVE_TIME_WRITE, struct.pack('<HH', position, time_ms))


def load_or_unload(servo_id: int, load: bool) -> bytes:
    """Torque on (load) or off (unload: the motor free)."""
    return encode(servo_id, LOAD_OR_UNLOAD_WRITE, bytes([1 if load else 0]))


def id_write(servo_id: int, new_id: int) -> bytes:
    """Give a servo (or, to 254, the one servo on the bus) the id `new_id` (0-253)."""
    if not 0 <= new_id <= MAX_ID:
        raise ValueError(f'new id {new_id}: 0-{MAX_ID}')
    return encode(servo_id, ID_WRITE, bytes([new_id]))


def read_request(servo_id: int, cmd: int) -> bytes:
    """A read command (READS) to one servo (no parameters); ID_READ may go to 254."""
    if cmd not in READS:
        raise ValueError(f'command {cmd} is not a read this module knows: {sorted(READS)}')
    if servo_id == BROADCAST_ID and cmd != ID_READ:
        raise ValueError('a read goes to one servo: only ID_READ may be broadcast (the one '
                         'servo on the bus answers)')
    return encode(servo_id, cmd)


def answer(servo_id: int, cmd: int, value: int) -> bytes:
    """A servo's answer to a read (the emulator's side)."""
    return encode(servo_id, cmd, struct.pack(READS[cmd], value))


def answer_length(cmd: int) -> int:
    """Bytes of a servo's answer to the read `cmd`."""
    return struct.calcsize(READS[cmd]) + 6


@dataclass(frozen=True)
class Packet:
    servo_id: int
    cmd: int
    params: bytes

    def value(self) -> Optional[int]:
        """The answer's value, if this is an answer to a read (its parameters' size): None
        for a request, e.g. the host's own read echoed on a one-wire bus (no parameters)."""
        fmt = READS.get(self.cmd)
        if fmt is None or len(self.params) != struct.calcsize(fmt):
            return None
        return struct.unpack(fmt, self.params)[0]


class Parser:
    """Packets from a byte stream fed in pieces of any size, down to one byte. Bytes before
    a header are skipped (noise, a packet cut short); a packet whose checksum is wrong is
    dropped and counted (checksum_errors), and the search resumes one byte after its first
    header byte, so a good packet that followed garbage is still found. LEN < 3 or beyond
    MAX_LENGTH is no packet of the protocol (a corrupted LEN would otherwise hold the search
    until that many bytes came): counted as a framing error, skipped the same way."""

    def __init__(self) -> None:
        self.buf = bytearray()
        self.checksum_errors = 0
        self.framing_errors = 0

    def reset(self) -> None:
        self.buf.clear()

    def feed(self, data: bytes) -> List[Packet]:
        self.buf += data
        out: List[Packet] = []
        while True:
            start = self.buf.find(HEADER)
            if start < 0:       # keep a last 0x55: the first half of a header
                del self.buf[:max(0, len(self.buf) - 1)]
                return out
            del self.buf[:start]
            if len(self.buf) < 4:
                return out
            length = self.buf[3]
            if not 3 <= length <= MAX_LENGTH:
                self.framing_errors += 1
                del self.buf[:1]
                continue
            if len(self.buf) < length + 3:
                return out
            servo_id, cmd = self.buf[2], self.buf[4]
            params = bytes(self.buf[5:length + 2])
            if self.buf[length + 2] != checksum(servo_id, length, cmd, params):
                self.checksum_errors += 1
                del self.buf[:1]
                continue
            del self.buf[:length + 3]
            out.append(Packet(servo_id, cmd, params))
