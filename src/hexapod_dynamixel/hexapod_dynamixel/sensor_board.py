"""Wire protocol of the foot-force / IMU board (a microcontroller on a serial port); no ROS.

Request/response, one exchange per control tick, little endian:

    frame   = A5 5A | type (u8) | seq (u8) | len (u16) | payload (len bytes) | crc (u16)
    crc     = CRC-16/CCITT-FALSE (poly 0x1021, init 0xFFFF) over type..payload
    request = type 0x01, len 0              (the host asks for one sample)
    sample  = type 0x81, payload:
              u32 board time (us) | u8 flags (bit0 imu valid, bit1 pose valid) |
              6 x 3 f32 foot force (N)   in {leg}_foot, load convention (z > 0 pressing)
              6 x 3 f32 foot torque (N m) |
              4 f32 IMU orientation (w x y z) | 3 f32 gyro (rad/s) | 3 f32 accel (m/s^2) |
              7 f32 torso pose (x y z, w x y z) from a motion-capture input, if flag bit1
    legs in the order lf lm lr rf rm rr. A frame with a bad CRC or length is dropped.
"""
from __future__ import annotations

from dataclasses import dataclass
import struct
from typing import Optional

import numpy as np

from .framing import FramedParser

SYNC = b'\xa5\x5a'
REQUEST, SAMPLE = 0x01, 0x81
_SAMPLE_FMT = '<IB' + 'f' * (18 + 18 + 4 + 3 + 3 + 7)
SAMPLE_SIZE = struct.calcsize(_SAMPLE_FMT)
FLAG_IMU, FLAG_POSE = 1, 2


def crc16_ccitt(data: bytes, crc: int = 0xFFFF) -> int:
    for b in data:
        crc ^= b << 8
        for _ in range(8):
            crc = ((crc << 1) ^ 0x1021) if crc & 0x8000 else (crc << 1)
            crc &= 0xFFFF
    return crc


def frame(ftype: int, seq: int, payload: bytes = b'') -> bytes:
    body = struct.pack('<BBH', ftype, seq & 0xFF, len(payload)) + payload
    return SYNC + body + struct.pack('<H', crc16_ccitt(body))


@dataclass
class Sample:
    board_time_us: int
    flags: int
    force: np.ndarray      # (6, 3)
    torque: np.ndarray     # (6, 3)
    imu_quat: np.ndarray   # (4,)
    gyro: np.ndarray
    accel: np.ndarray
    pose: np.ndarray       # (7,) x y z w x y z

    def encode(self) -> bytes:
        vals = [*self.force.ravel(), *self.torque.ravel(), *self.imu_quat, *self.gyro,
                *self.accel, *self.pose]
        return struct.pack(_SAMPLE_FMT, self.board_time_us & 0xFFFFFFFF, self.flags, *vals)

    @staticmethod
    def decode(payload: bytes) -> 'Sample':
        if len(payload) != SAMPLE_SIZE:
            raise ValueError(f'sample payload of {len(payload)} bytes, expected {SAMPLE_SIZE}')
        v = struct.unpack(_SAMPLE_FMT, payload)
        f = np.array(v[2:], float)
        return Sample(v[0], v[1], f[0:18].reshape(6, 3), f[18:36].reshape(6, 3), f[36:40],
                      f[40:43], f[43:46], f[46:53])


@dataclass
class Frame:
    ftype: int
    seq: int
    payload: bytes


class FrameParser(FramedParser[Frame]):
    """Incremental parser of frames; counts dropped (bad CRC / length) frames."""

    sync = SYNC
    header = 6          # sync, type, seq, len

    def __init__(self, max_len: int = 1024) -> None:
        super().__init__()
        self.max_len = max_len

    def length(self, buf: bytearray) -> Optional[int]:
        n = struct.unpack_from('<H', buf, 4)[0]
        return None if n > self.max_len else 8 + n

    def valid(self, raw: bytes) -> bool:
        return crc16_ccitt(raw[2:-2]) == struct.unpack_from('<H', raw, len(raw) - 2)[0]

    def decode(self, raw: bytes) -> Frame:
        ftype, seq = raw[2], raw[3]
        return Frame(ftype, seq, raw[6:-2])
