"""Bring-up of a robot on a stand, over the servo bus (docs/hardware.md, "Bring-up"): what
answers (scan), the shared opening and reading of the bus for calibration.py and
leg_check.py; no ROS. One program owns a serial port: stop the driver first.

`hexapod robot scan` pings every id of a range (one PING each; the config's ids that do not
answer are pinged again, up to five times, so a missed status packet is not called a missing
servo), and reads each servo that answers: its Model Number (the PING's answer), Firmware
Version, present voltage and temperature (models.py's addresses), and its hardware error
bits (Protocol 2.0: Hardware Error Status; 1.0: the status packet's error byte). Each row is
then checked against the servo config and the health limits (faults.HealthLimits): a config
id that does not answer is missing, an id that answers but is not in the config is
unexpected, another model number is a wrong model, a reading beyond the limits is named
with the limit. The scan is clean when nothing is named.
"""
from __future__ import annotations

from contextlib import contextmanager
from dataclasses import dataclass, field
import sys
import time
from typing import Callable, Dict, Iterator, List, Mapping, Optional, Sequence, Tuple, TypeVar

from .bus import open_port, ServoBus
from .faults import fault_names, HealthLimits
from .models import BY_NUMBER
from .units import ServoConfig

ALL_IDS = range(0, 253)         # a Dynamixel's ids: 0-252 (253 and 254 are reserved)
RETRIES = 5                     # pings of a config id that did not answer the first
T = TypeVar('T')


def parse_ids(text: str) -> List[int]:
    """'1-18,30' -> [1, ..., 18, 30]; ValueError naming a bad part."""
    out: List[int] = []
    for part in filter(None, (p.strip() for p in text.split(','))):
        lo, _, hi = part.partition('-')
        try:
            first, last = int(lo), int(hi or lo)
        except ValueError:
            raise ValueError(f'ids: {part!r} is not N or N-M') from None
        if not 0 <= first <= last <= ALL_IDS[-1]:
            raise ValueError(f'ids: {part!r} is not within 0-{ALL_IDS[-1]}')
        out += range(first, last + 1)
    if not out:
        raise ValueError('ids: none given')
    return sorted(set(out))


@dataclass
class ServoRow:
    """One id of a scan: what answered and what is wrong with it."""

    dxl_id: int
    joint: str = ''                 # the config's joint at this id ('' : none)
    number: Optional[int] = None    # Model Number; None: no answer
    firmware: Optional[int] = None
    voltage: Optional[float] = None
    temperature: Optional[float] = None
    errors: str = ''                # hardware error bits, by name
    problems: List[str] = field(default_factory=list)

    @property
    def model(self) -> str:
        if self.number is None:
            return '-'
        m = BY_NUMBER.get(self.number)
        return f'{m.name} ({self.number})' if m else f'unknown ({self.number})'


@contextmanager
def servo_bus(config: ServoConfig, port_name: str, ids: Sequence[int] = ()
              ) -> Iterator[ServoBus]:
    """The servo bus of `config` on `port_name` (the config's ids unless `ids`); torque
    off and the port closed however the block ends (an error, Ctrl-C: the exchange it
    interrupted released first); the servos that did not take the torque off named on
    standard error."""
    import dynamixel_sdk as dxl
    port = open_port(dxl, port_name, config.baudrate)
    bus = ServoBus(dxl, port, config.protocol, config.model,
                   list(ids) or [s.dxl_id for s in config.servos.values()])
    try:
        yield bus
    finally:
        try:
            bus.release()
            if bus.torque(False, tries=5):
                print(f'warning: torque off not acknowledged by every servo on {port_name}: '
                      'check them (hexapod robot scan)', file=sys.stderr, flush=True)
        finally:
            port.closePort()


def retried(bus: ServoBus, exchange: Callable[[], Optional[T]], tries: int) -> Optional[T]:
    """`exchange`'s answer, up to `tries` times while it is None (no answer: the input
    cleared between, since a status packet that came late spoils the next exchange)."""
    for k in range(tries):
        answer = exchange()
        if answer is not None:
            return answer
        bus.port.clearPort()
        time.sleep(0.02 * k)
    return None


def ping(bus: ServoBus, dxl_id: int, tries: int = 1) -> Optional[int]:
    """The model number of `dxl_id`, up to `tries` pings."""
    return retried(bus, lambda: bus.ping(dxl_id), tries)


def torque_enabled(bus: ServoBus) -> Dict[int, Optional[int]]:
    """Every servo's Torque Enable register by id (None: no answer to three READs)."""
    return {i: retried(bus, lambda: bus.read_byte(i, bus.model.torque_enable), 3)
            for i in bus.ids}


def require_servos(bus: ServoBus, config: ServoConfig) -> None:
    """Every servo of the config answers as its model (pinged up to RETRIES times), or
    RuntimeError naming those that do not: calibrate and check need them all."""
    numbers = {s.joint: ping(bus, s.dxl_id, RETRIES) for s in config.servos.values()}
    bad = [f'{j} (id {config.servos[j].dxl_id}: ' + ('no answer' if n is None else
                                                     f'model number {n}') + ')'
           for j, n in numbers.items() if n != config.model.number]
    if bad:
        raise RuntimeError(f'not every servo answers as a {config.model.name}: '
                           f'{", ".join(bad)}; hexapod robot scan tells more')


def read_row(bus: ServoBus, row: ServoRow, protocol: float) -> None:
    """A servo's firmware, voltage, temperature and hardware errors into `row`."""
    row.firmware = retried(bus, lambda: bus.read_byte(row.dxl_id, bus.model.firmware_addr), 3)
    health = retried(bus, lambda: bus.health(row.dxl_id), 3)
    if health is None:
        row.problems.append('no answer to a READ of its voltage and temperature')
        return
    row.voltage, row.temperature = health.voltage, health.temperature
    bits = health.error     # 1.0: the status packet's error byte; 2.0: Hardware Error Status
    if protocol == 2.0:
        bits = retried(bus, lambda: bus.read_byte(row.dxl_id, bus.model.hardware_error), 3)
    if bits is None:
        row.problems.append('no answer to a READ of its hardware error status')
    elif bits and fault_names(protocol, bits) != f'status {bits}':
        row.errors = fault_names(protocol, bits)


def scan(bus: ServoBus, config: ServoConfig, ids: Sequence[int],
         limits: HealthLimits) -> List[ServoRow]:
    """Every id of `ids` and of the config, pinged, read and checked (module docstring);
    the rows that answered or are the config's, by id."""
    joints = {s.dxl_id: s.joint for s in config.servos.values()}
    rows: Dict[int, ServoRow] = {}
    for i in sorted(set(ids) | set(joints)):
        number = ping(bus, i, RETRIES if i in joints else 1)
        if number is None and i not in joints:
            continue
        row = rows[i] = ServoRow(i, joints.get(i, ''), number)
        if number is None:
            row.problems.append('missing: does not answer')
            continue
        if i not in joints:
            row.problems.append('unexpected: not in the servo config')
        if number != config.model.number:
            row.problems.append(f'wrong model: {row.model}, the config says '
                                f'{config.model.name} ({config.model.number})')
        if number == config.model.number or _same_table(number, config):
            read_row(bus, row, config.protocol)
        if row.errors:
            row.problems.append(f'hardware error: {row.errors}')
        if row.voltage is not None:
            bad = limits.violations(row.voltage, row.temperature)
            row.problems += [bad] if bad else []
    return [rows[i] for i in sorted(rows)]


def _same_table(number: int, config: ServoConfig) -> bool:
    """Whether a servo of model `number` has the config model's health registers (an
    AX-18A on an AX-12A's bus does; an unknown model is not read)."""
    m = BY_NUMBER.get(number)
    c = config.model
    return m is not None and (m.firmware_addr, m.voltage_addr, m.voltage_size,
                              m.temperature_addr) == (c.firmware_addr, c.voltage_addr,
                                                      c.voltage_size, c.temperature_addr)


def _cell(value, fmt: str) -> str:
    return '-' if value is None else format(value, fmt)


def scan_table(rows: Sequence[ServoRow]) -> str:
    """The scan as a table, a row per id, and its verdict per row."""
    head = ('id', 'joint', 'model', 'fw', 'voltage', 'temp', 'errors', 'verdict')
    lines = [head] + [(str(r.dxl_id), r.joint or '-', r.model, _cell(r.firmware, 'd'),
                       _cell(r.voltage, '.1f') + ' V' * (r.voltage is not None),
                       _cell(r.temperature, '.0f') + ' C' * (r.temperature is not None),
                       r.errors or '-', '; '.join(r.problems) or 'ok') for r in rows]
    widths = [max(len(line[k]) for line in lines) for k in range(len(head) - 1)]
    return '\n'.join('  '.join(c.ljust(w) for c, w in zip(line, widths)) + '  ' + line[-1]
                     for line in lines)


def scan_summary(rows: Sequence[ServoRow], config: ServoConfig) -> Tuple[str, bool]:
    """One line: how many of the config's servos answer, and what is wrong; clean?"""
    wanted = {s.dxl_id for s in config.servos.values()}
    found = sum(1 for r in rows if r.dxl_id in wanted and r.number is not None)
    bad = [r for r in rows if r.problems]
    text = f'{found} of {len(wanted)} servos of the config answer'
    if not bad:
        return text + ': all as the config says, within the health limits', True
    return text + f'; {len(bad)} with problems: ' + ', '.join(
        f'id {r.dxl_id}' + (f' ({r.joint})' if r.joint else '') for r in bad), False


def read_ticks(bus: ServoBus, tries: int = 3) -> Dict[int, Tuple[int, int]]:
    """Every servo's present position and effort (raw units) by id: one tick's read,
    retried `tries` times; RuntimeError when the bus does not answer."""
    for _ in range(tries):
        read = bus.read()
        if read is not None:
            out = {}
            for i, (data, _) in read.items():
                pos, _, effort = bus.model.decode(data)
                out[i] = (pos, effort)
            return out
        bus.port.clearPort()
    raise RuntimeError(f'no answer to {tries} reads of the present positions: scan the bus '
                       '(hexapod robot scan)')


class Joints:
    """The servos of a config as joints: present angles and efforts (rad, N m) by joint
    name, goals by joint name within the joint limits (units.py's maps)."""

    def __init__(self, bus: ServoBus, config: ServoConfig,
                 limits: Mapping[str, Tuple[float, float]]) -> None:
        self.bus, self.config, self.limits = bus, config, limits

    def ticks(self) -> Dict[int, int]:
        """Present positions (ticks) by id."""
        return {i: pos for i, (pos, _) in read_ticks(self.bus).items()}

    def read(self) -> Dict[str, Tuple[float, float]]:
        raw = read_ticks(self.bus)
        return {j: (s.to_angle(raw[s.dxl_id][0]), self.config.effort(s, raw[s.dxl_id][1]))
                for j, s in self.config.servos.items()}

    def write(self, goals: Mapping[str, float]) -> None:
        out = []
        for j, angle in goals.items():
            lo, hi = self.limits[j]
            out.append((self.config.servos[j].dxl_id,
                        self.config.servos[j].to_ticks(min(max(angle, lo), hi))))
        if not self.bus.write_goals(out):
            raise RuntimeError('the goal positions could not be sent')
