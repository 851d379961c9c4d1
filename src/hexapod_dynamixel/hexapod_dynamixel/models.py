"""The Dynamixel models the driver speaks to: which protocol, the control-table addresses it
uses, and the units of position, speed and effort; no ROS.

From the ROBOTIS e-Manual, each model's "Control Table" page:

- AX-12A / AX-18A (Protocol 1.0 only): Torque Enable 24 (1 byte), Goal Position 30 (2),
  Present Position 36 (2), Present Speed 38 (2), Present Load 40 (2), Present Voltage 42,
  Present Temperature 43. Position 0-1023 over 300 deg (0.29 deg a step), 512 at the centre.
  Speed and load are 10 bits of magnitude and a direction bit (bit 10: 0 CCW, 1 CW); speed
  about 0.111 rpm a unit, load about 0.1 % of the maximum torque a unit (1023: 100 %). No
  SYNC_READ and no BULK_READ: a driver reads each servo in turn.
- MX-28 / MX-64 / MX-106 (Protocol 1.0 firmware): the AX's addresses for these registers,
  position 0-4095 over 360 deg (0.088 deg), 2048 at the centre, speed 0.114 rpm a unit, load
  as the AX's; BULK_READ reads them all in one exchange.
- X series, XM430-W350 / XL430-W250 (Protocol 2.0): Torque Enable 64, Hardware Error Status
  70, Goal Position 116 (4), Present Current 126 (2, 2.69 mA a unit, XM430), Present
  Velocity 128 (4, 0.229 rpm a unit), Present Position 132 (4, 4096 a turn, 2048 at the
  centre); SYNC_READ reads them all. (XL430 reports a Present Load at 126, 0.1 % a unit.)

Health registers and limits (the same pages): Firmware Version 2 (AX/MX) or 6 (X); Present
Voltage 42 (1 byte, 0.1 V) and Present Temperature 43 (1 byte, deg C) on AX/MX, Present Input
Voltage 144 (2 bytes, 0.1 V) and Present Temperature 146 on the X series. The operating
range of each model's "Specifications" table: AX-12A/AX-18A input voltage 9.0-12.0 V,
operating temperature up to 70 deg C; MX-28/64/106 and XM430-W350 10.0-14.8 V, up to 80 deg C.
The servo's own alarm (its Temperature Limit, Min/Max Voltage Limit registers' initial
values): 70 deg C and 6.0-14.0 V (AX), 80 deg C and 6.0-16.0 V (MX), 80 deg C and 9.5-16.0 V
(XM430): a servo flags a voltage only far outside the range it is specified for.
"""
from __future__ import annotations

from dataclasses import dataclass
import math
import struct
from typing import Dict, Tuple

from . import protocol as P2
from . import protocol1 as P1


@dataclass(frozen=True)
class Model:
    """One Dynamixel model's protocol, addresses and units."""

    name: str
    number: int             # the Model Number register's value (address 0)
    protocol: float         # 1.0 or 2.0
    steps: int              # position steps over `span` (rad)
    span: float             # rad the position steps cover
    rpm_per_unit: float     # present speed / velocity unit
    effort: str             # 'load' (fraction of max torque, 10 bits + direction) | 'current'
    torque_enable: int
    goal_position: int
    goal_size: int          # bytes of goal position
    read_addr: int          # the present block: position, speed, effort, as read_format
    read_size: int
    bulk_read: bool         # Protocol 1.0 BULK_READ (MX only); Protocol 2.0 uses SYNC_READ
    hardware_error: int = -1    # Protocol 2.0 Hardware Error Status address; -1: none (1.0:
    #                             the status packet's error byte carries the faults)
    firmware_addr: int = 2      # Firmware Version (1 byte)
    voltage_addr: int = 42      # present (input) voltage, 0.1 V a unit
    voltage_size: int = 1
    temperature_addr: int = 43  # present temperature, deg C (1 byte)
    voltage_range: Tuple[float, float] = (9.0, 12.0)   # V, the specified input voltage
    max_temperature: float = 70.0   # deg C, the specified operating temperature's top
    alarm_voltage: Tuple[float, float] = (6.0, 14.0)   # V, the servo's own voltage alarm

    @property
    def ticks_per_rad(self) -> float:
        return self.steps / self.span

    @property
    def centre(self) -> int:
        return self.steps // 2

    @property
    def max_tick(self) -> int:
        return self.steps - 1

    def decode(self, data: bytes) -> Tuple[int, int, int]:
        """(position ticks, signed speed units, signed effort units) of the present block."""
        if self.protocol == 2.0:
            cur, vel, pos = struct.unpack('<hii', data)
            return pos, vel, cur
        pos, speed, load = struct.unpack('<HHH', data)
        return pos, signed10(speed), signed10(load)

    def encode(self, position: int, speed: int, effort: int) -> bytes:
        """The present block a servo of this model answers (the emulator's side)."""
        if self.protocol == 2.0:
            return struct.pack('<hii', effort, speed, position)
        return struct.pack('<HHH', position, unsigned10(speed), unsigned10(effort))


def signed10(raw: int) -> int:
    """AX/MX speed or load: bits 0-9 the magnitude, bit 10 set for CW (negative)."""
    magnitude = raw & 0x3FF
    return -magnitude if raw & 0x400 else magnitude


def unsigned10(value: int) -> int:
    """The inverse of signed10, the magnitude saturated at 1023."""
    magnitude = min(abs(int(value)), 0x3FF)
    return magnitude | (0x400 if value < 0 else 0)


_P1_READ = dict(torque_enable=24, goal_position=30, goal_size=2, read_addr=36, read_size=6)
_P2_READ = dict(torque_enable=P2.TORQUE_ENABLE, goal_position=P2.GOAL_POSITION, goal_size=4,
                read_addr=P2.PRESENT_CURRENT, read_size=10,
                hardware_error=P2.HARDWARE_ERROR_STATUS, firmware_addr=6, voltage_addr=144,
                voltage_size=2, temperature_addr=146, voltage_range=(10.0, 14.8),
                max_temperature=80.0, alarm_voltage=(9.5, 16.0))
_MX = dict(voltage_range=(10.0, 14.8), max_temperature=80.0, alarm_voltage=(6.0, 16.0))
_AX_SPAN = math.radians(300.0)
MODELS: Dict[str, Model] = {m.name: m for m in (
    Model('ax12a', 12, 1.0, 1024, _AX_SPAN, 0.111, 'load', bulk_read=False, **_P1_READ),
    Model('ax18a', 18, 1.0, 1024, _AX_SPAN, 0.111, 'load', bulk_read=False, **_P1_READ),
    Model('mx28', 29, 1.0, 4096, 2 * math.pi, 0.114, 'load', bulk_read=True, **_P1_READ,
          **_MX),
    Model('mx64', 310, 1.0, 4096, 2 * math.pi, 0.114, 'load', bulk_read=True, **_P1_READ,
          **_MX),
    Model('mx106', 320, 1.0, 4096, 2 * math.pi, 0.114, 'load', bulk_read=True, **_P1_READ,
          **_MX),
    Model('xm430_w350', 1020, 2.0, 4096, 2 * math.pi, 0.229, 'current', bulk_read=False,
          **_P2_READ),
)}
BY_NUMBER = {m.number: m for m in MODELS.values()}
LOAD_FULL_SCALE = 1023      # present load at 100 % of the maximum torque (e-Manual)
PROTOCOL_ERRORS = {1.0: P1.HARDWARE_ERRORS, 2.0: P2.ERR_ALERT}


def model(name: str) -> Model:
    """A model by name (ValueError naming the known ones)."""
    if name not in MODELS:
        raise ValueError(f'unknown Dynamixel model {name!r}; known: {", ".join(MODELS)}')
    return MODELS[name]
