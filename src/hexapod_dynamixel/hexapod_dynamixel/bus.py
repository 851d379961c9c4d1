"""The servo bus through the vendor's dynamixel-sdk, Protocol 1.0 or 2.0 as the servo config
says; no ROS (the driver node owns the port and calls these each tick).

One tick's exchanges, per protocol (e-Manual, "Protocol 1.0" / "Protocol 2.0"):

- 2.0 (X series): one SYNC_READ of the present block of every servo, one SYNC_WRITE of
  the goals.
- 1.0, MX: one BULK_READ (0x92) of every servo's present block, one SYNC_WRITE. The SDK's
  GroupBulkRead.txPacket passes Protocol 1.0's bulkReadTx an argument it does not take
  (dynamixel-sdk 4.1.0), so the packet is sent with PacketHandler.bulkReadTx and each status
  read with readRx, which is what GroupBulkRead would do.
- 1.0, AX: no SYNC_READ and no BULK_READ: one READ per servo (8 bytes out, 12 back), then one
  SYNC_WRITE. At 1 Mbps 20 bytes are 0.2 ms of wire a servo, 3.6 ms for 18, plus each
  servo's Return Delay Time (AX default 250 x 2 us = 0.5 ms; PhantomX setups set it to 0)
  and, on a USB adapter, a USB round trip per READ (about 1 ms with the FTDI latency timer
  at 1 ms, 16 ms at its default): 18 to 40 ms a tick, within 50 ms at 20 Hz only with the
  latency timer at 1 ms (docs/hardware.md).
"""
from __future__ import annotations

from pathlib import Path
import struct
from typing import Dict, List, NamedTuple, Optional, Sequence, Tuple

from . import protocol as P2
from .models import Model

Read = Dict[int, Tuple[bytes, int]]     # id -> (present block, status error byte)


class Health(NamedTuple):
    voltage: float          # V
    temperature: float      # deg C
    error: int              # the status packet's error byte


def open_port(dxl, name: str, baudrate: int):
    """The SDK's PortHandler on `name`, open at `baudrate`; ValueError naming what failed."""
    if not Path(name).exists():
        raise ValueError(f'servo port {name} does not exist')
    port = dxl.PortHandler(name)
    if not port.openPort() or not port.setBaudRate(baudrate):
        raise ValueError(f'cannot open {name} at {baudrate} baud')
    return port


class ServoBus:
    """The servos of one bus, one model, through the SDK's PacketHandler of its protocol."""

    def __init__(self, dxl, port, protocol: float, model: Model, ids: Sequence[int]) -> None:
        self.dxl, self.port, self.model, self.ids = dxl, port, model, list(ids)
        self.protocol = protocol
        self.ph = dxl.PacketHandler(protocol)
        self.writer = dxl.GroupSyncWrite(port, self.ph, model.goal_position, model.goal_size)
        self.read_errors = 0

    def ok(self, result: int) -> bool:
        return result == self.dxl.COMM_SUCCESS

    def ping(self, dxl_id: int) -> Optional[int]:
        """The servo's model number, or None when it does not answer, or answers its READ of
        the model number with an earlier exchange's late status (no parameters: dynamixel-sdk
        4.1.0's Protocol 1.0 ping then indexes an empty list; the caller's retry clears the
        input)."""
        try:
            number, result, _ = self.ph.ping(self.port, dxl_id)
        except IndexError:
            return None
        return number if self.ok(result) else None

    def release(self) -> None:
        """The port free for a new exchange after one was interrupted (Ctrl-C inside the
        SDK leaves PortHandler.is_using set, and every later exchange would then fail
        COMM_PORT_BUSY, a torque off included), its input cleared."""
        self.port.is_using = False
        self.port.clearPort()

    def torque(self, on: bool, tries: int = 2) -> int:
        """Torque enable (or disable) on every servo, each write tried up to `tries` times
        (the input cleared between: a late status spoils the next exchange); the servos
        whose writes all failed."""
        failed = 0
        for i in self.ids:
            for _ in range(tries):
                result, err = self.ph.write1ByteTxRx(self.port, i, self.model.torque_enable,
                                                     1 if on else 0)
                if self.ok(result) and not err & 0x7F:
                    break
                self.port.clearPort()
            else:
                failed += 1
        return failed

    def read(self) -> Optional[Read]:
        """Every servo's present block and error byte (module docstring); None if one failed."""
        m = self.model
        if self.protocol == 2.0:
            sent = self.ph.syncReadTx(self.port, m.read_addr, m.read_size, list(self.ids),
                                      len(self.ids), False)
            return self._receive() if self.ok(sent) else None
        if m.bulk_read:
            param: List[int] = []
            for i in self.ids:
                param += [m.read_size, i, m.read_addr]
            sent = self.ph.bulkReadTx(self.port, param, len(param))
            return self._receive() if self.ok(sent) else None
        out: Read = {}
        for i in self.ids:
            data, result, err = self.ph.readTxRx(self.port, i, m.read_addr, m.read_size)
            if not self.ok(result) or len(data) != m.read_size:
                self.read_errors += 1
                return None
            out[i] = (bytes(data), err)
        return out

    def _receive(self) -> Optional[Read]:
        out: Read = {}
        for i in self.ids:
            data, result, err = self.ph.readRx(self.port, i, self.model.read_size)
            if not self.ok(result) or len(data) != self.model.read_size:
                self.read_errors += 1
                return None
            out[i] = (bytes(data), err)
        return out

    def health(self, dxl_id: int) -> Optional[Health]:
        """The servo's present voltage and temperature (one READ: models.py's addresses);
        None if it did not answer."""
        m = self.model
        n = m.temperature_addr - m.voltage_addr + 1
        data, result, err = self.ph.readTxRx(self.port, dxl_id, m.voltage_addr, n)
        if not self.ok(result) or len(data) != n:
            return None
        volts = int.from_bytes(bytes(data[:m.voltage_size]), 'little') / 10.0
        return Health(volts, float(data[-1]), err)

    def read_byte(self, dxl_id: int, addr: int) -> Optional[int]:
        """One byte of the control table (firmware version, hardware error status)."""
        value, result, _ = self.ph.read1ByteTxRx(self.port, dxl_id, addr)
        return value if self.ok(result) else None

    def hardware_error(self, dxl_id: int, status_error: int) -> int:
        """The fault bits: Protocol 2.0 reads Hardware Error Status (-1 if that failed);
        Protocol 1.0's are the status packet's error byte itself."""
        if self.protocol != 2.0:
            return status_error
        value = self.read_byte(dxl_id, P2.HARDWARE_ERROR_STATUS)
        return -1 if value is None else value

    def write_goals(self, goals: Sequence[Tuple[int, int]]) -> bool:
        """One SYNC_WRITE of (id, goal ticks); False if it was not sent."""
        fmt = '<i' if self.model.goal_size == 4 else '<H'
        self.writer.clearParam()
        for dxl_id, ticks in goals:
            self.writer.addParam(dxl_id, list(struct.pack(fmt, ticks)))
        return self.ok(self.writer.txPacket())
