"""Dynamixel Protocol 2.0 packets (the servo side, for the emulator and wire tests); no ROS.

Packet: FF FF FD 00 | ID | LEN_L LEN_H | INST | params | CRC_L CRC_H, LEN = len(params) + 3,
CRC-16 (polynomial 0x8005, initial 0, not reflected) over everything before it, byte stuffing
(FF FF FD -> FF FF FD FD) inside INST..params. A status packet has INST 0x55 and an error
byte first in its parameters (bit 7: hardware alert; bits 0-6: the result code).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import List, Optional, Tuple

from .framing import FramedParser

HEADER = bytes([0xFF, 0xFF, 0xFD, 0x00])
BROADCAST_ID = 0xFE

PING, READ, WRITE, REBOOT, STATUS, SYNC_READ, SYNC_WRITE = 0x01, 0x02, 0x03, 0x08, 0x55, \
    0x82, 0x83

# status error codes (low 7 bits) and the alert bit
ERR_NONE, ERR_RESULT_FAIL, ERR_INSTRUCTION, ERR_CRC, ERR_DATA_RANGE, ERR_DATA_LENGTH, \
    ERR_DATA_LIMIT, ERR_ACCESS = range(8)
ERR_ALERT = 0x80

# X-series control table (XM430 / XL430), the addresses the driver uses
MODEL_NUMBER, TORQUE_ENABLE, HARDWARE_ERROR_STATUS = 0, 64, 70
GOAL_POSITION, PRESENT_CURRENT, PRESENT_VELOCITY, PRESENT_POSITION = 116, 126, 128, 132
# hardware error status bits
HW_INPUT_VOLTAGE, HW_OVERHEATING, HW_ENCODER, HW_ELECTRICAL_SHOCK, HW_OVERLOAD = 0, 2, 3, 4, 5


def crc16(data: bytes, crc: int = 0) -> int:
    for b in data:
        crc ^= b << 8
        for _ in range(8):
            crc = ((crc << 1) ^ 0x8005) if crc & 0x8000 else (crc << 1)
            crc &= 0xFFFF
    return crc


def _stuff(body: bytes) -> bytes:
    out = bytearray()
    for b in body:
        out.append(b)
        if len(out) >= 3 and out[-3:] == b'\xff\xff\xfd':
            out.append(0xFD)
    return bytes(out)


def _unstuff(body: bytes) -> bytes:
    out = bytearray()
    i = 0
    while i < len(body):
        out.append(body[i])
        if len(out) >= 3 and out[-3:] == b'\xff\xff\xfd' and i + 1 < len(body) and \
                body[i + 1] == 0xFD:
            i += 1
        i += 1
    return bytes(out)


def build(dxl_id: int, inst: int, params: bytes = b'') -> bytes:
    body = _stuff(bytes([inst]) + bytes(params))
    n = len(body) + 2
    pkt = HEADER + bytes([dxl_id, n & 0xFF, n >> 8]) + body
    c = crc16(pkt)
    return pkt + bytes([c & 0xFF, c >> 8])


def status(dxl_id: int, error: int = 0, params: bytes = b'') -> bytes:
    return build(dxl_id, STATUS, bytes([error]) + bytes(params))


@dataclass
class Packet:
    dxl_id: int
    inst: int
    params: bytes


class Parser(FramedParser[Packet]):
    """Incremental parser: feed() bytes, get whole packets; `dropped` counts CRC errors (a
    packet with a bad CRC is dropped, as a servo does)."""

    sync = HEADER
    header = 7          # header, id, length

    def length(self, buf: bytearray) -> Optional[int]:
        return 7 + (buf[5] | (buf[6] << 8))

    def valid(self, raw: bytes) -> bool:
        return crc16(raw[:-2]) == (raw[-2] | (raw[-1] << 8))

    def decode(self, raw: bytes) -> Packet:
        body = _unstuff(raw[7:-2])
        return Packet(raw[4], body[0], body[1:])


def u16(b: bytes, i: int = 0) -> int:
    return b[i] | (b[i + 1] << 8)


def parse_sync(params: bytes, write: bool) -> Tuple[int, int, List[Tuple[int, bytes]]]:
    """(address, length, [(id, data)]) of a SYNC_READ (data empty) or SYNC_WRITE."""
    addr, length = u16(params, 0), u16(params, 2)
    rest = params[4:]
    items: List[Tuple[int, bytes]] = []
    step = 1 + length if write else 1
    for k in range(0, len(rest) - step + 1, step):
        items.append((rest[k], bytes(rest[k + 1:k + step]) if write else b''))
    return addr, length, items
