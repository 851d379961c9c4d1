"""The driver's safety decisions, apart from the node (driver_node.py calls them): when the
torque goes off, why, and what /diagnostics says about it; no ROS, no bus.

Events and what they decide (docs/hardware.md, "Safety and faults"):

- a servo's hardware fault (Protocol 2.0's alert bit and Hardware Error Status, Protocol
  1.0's error byte) -> faulted: torque off until the driver is restarted;
- `max_failed_ticks` failed bus ticks in a row -> faulted;
- a servo's present temperature at or above `max_temperature`, or its voltage outside
  [`min_voltage`, `max_voltage`] -> faulted, the servo, its reading and the limit named. The
  limits' defaults are the model's specified operating range (models.py, from the e-Manual:
  AX-12A 9.0-12.0 V and 70 deg C, XM430-W350 10.0-14.8 V and 80 deg C);
- no command for `command_timeout` s -> torque off, back on when commands return (a dead
  planner or leg node: the watchdog);
- shutdown, Ctrl-C, SIGTERM, an exception in the driver -> torque off (the node's close(),
  which run_node calls whatever ended the run).

A fault keeps its first reason: the one that made the driver go safe.
"""
from __future__ import annotations

from dataclasses import dataclass, field
import math
from typing import Dict, Optional, Tuple

from . import protocol as P
from . import protocol1 as P1
from .models import Model

HW_NAMES = {P.HW_INPUT_VOLTAGE: 'input voltage', P.HW_OVERHEATING: 'overheating',
            P.HW_ENCODER: 'motor encoder', P.HW_ELECTRICAL_SHOCK: 'electrical shock',
            P.HW_OVERLOAD: 'overload'}


def fault_names(protocol: float, bits: int) -> str:
    """A servo's fault bits by name: Protocol 2.0's Hardware Error Status (-1: unread),
    Protocol 1.0's status error byte (its hardware bits)."""
    if protocol == 2.0:
        names = [n for b, n in HW_NAMES.items() if bits >= 0 and bits & (1 << b)]
    else:
        names = P1.error_names(bits & P1.HARDWARE_ERRORS)
    return ', '.join(names) or f'status {bits}'


@dataclass(frozen=True)
class HealthLimits:
    """A servo's health limits: deg C, V (validated: finite, min < max)."""

    max_temperature: float
    min_voltage: float
    max_voltage: float

    def __post_init__(self) -> None:
        values = (self.max_temperature, self.min_voltage, self.max_voltage)
        if not all(math.isfinite(v) for v in values) or not \
                0 < self.min_voltage < self.max_voltage or self.max_temperature <= 0:
            raise ValueError(f'health limits must be finite, 0 < min_voltage < max_voltage '
                             f'and max_temperature > 0, got {self}')

    @classmethod
    def of(cls, model: Model) -> 'HealthLimits':
        """The model's specified operating range (module docstring)."""
        return cls(model.max_temperature, *model.voltage_range)

    def violations(self, voltage: float, temperature: float) -> str:
        """What is out of range in one reading ('' if nothing), with the limit."""
        out = []
        if temperature >= self.max_temperature:
            out.append(f'overheating: {temperature:.0f} C >= {self.max_temperature:g} C')
        if voltage < self.min_voltage:
            out.append(f'under-voltage: {voltage:.1f} V < {self.min_voltage:g} V')
        elif voltage > self.max_voltage:
            out.append(f'over-voltage: {voltage:.1f} V > {self.max_voltage:g} V')
        return ', '.join(out)

    def as_values(self) -> Dict[str, str]:
        return {'limit_max_temperature_c': f'{self.max_temperature:g}',
                'limit_min_voltage_v': f'{self.min_voltage:g}',
                'limit_max_voltage_v': f'{self.max_voltage:g}'}


@dataclass
class Safety:
    """The decisions of one driver run (module docstring); `faulted` is why it went safe."""

    limits: HealthLimits
    command_timeout: float
    max_failed_ticks: int
    faulted: str = ''
    failed_in_row: int = 0
    health: Dict[str, Tuple[float, float]] = field(default_factory=dict)  # joint: (V, C)
    health_faults: Dict[str, str] = field(default_factory=dict)
    hardware_faults: Dict[str, str] = field(default_factory=dict)

    def _fault(self, why: str) -> Optional[str]:
        """`why`, when it is the reason the driver now goes safe (None if already faulted)."""
        if self.faulted:
            return None
        self.faulted = why
        return why

    def bus_tick(self, ok: bool) -> Optional[str]:
        """A tick's bus read succeeded or failed; the reason to go safe, if now."""
        self.failed_in_row = 0 if ok else self.failed_in_row + 1
        if self.failed_in_row >= self.max_failed_ticks:
            return self._fault(f'{self.failed_in_row} bus ticks in a row failed')
        return None

    def hardware_error(self, joint: str, dxl_id: int, names: str) -> Optional[str]:
        """A servo reported a hardware fault (its names); the reason to go safe, if now."""
        if joint in self.hardware_faults:
            return None
        self.hardware_faults[joint] = names
        return self._fault(f'servo {dxl_id} ({joint}) reports {names}')

    def health_reading(self, joint: str, dxl_id: int, voltage: float,
                       temperature: float) -> Optional[str]:
        """One servo's present voltage and temperature; the reason to go safe, if now."""
        self.health[joint] = (voltage, temperature)
        bad = self.limits.violations(voltage, temperature)
        if not bad or joint in self.health_faults:
            return None
        self.health_faults[joint] = bad
        return self._fault(f'servo {dxl_id} ({joint}) {bad}')

    def watchdog(self, since_command: Optional[float], torque_on: bool) -> Optional[bool]:
        """The torque the command watchdog wants (False off, True back on, None: as it is),
        `since_command` s after the last command (None: none yet)."""
        if since_command is None or self.faulted:
            return None
        stale = since_command > self.command_timeout
        if stale and torque_on:
            return False
        if not stale and not torque_on:
            return True
        return None

    def values(self) -> Dict[str, str]:
        """/diagnostics key-values: the limits, the worst readings and every fault."""
        out = self.limits.as_values()
        out['limit_command_timeout_s'] = f'{self.command_timeout:g}'
        out['limit_max_failed_ticks'] = str(self.max_failed_ticks)
        if self.health:
            hot = max(self.health, key=lambda j: self.health[j][1])
            low = min(self.health, key=lambda j: self.health[j][0])
            out['max_temperature_c'] = f'{self.health[hot][1]:.0f} ({hot})'
            out['min_voltage_v'] = f'{self.health[low][0]:.1f} ({low})'
        out.update({f'hardware_error_{k}': v for k, v in self.hardware_faults.items()})
        out.update({f'health_fault_{k}': v for k, v in self.health_faults.items()})
        return out
