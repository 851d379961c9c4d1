"""An LX-16A robot's servo config (data/servos_lx16a.yaml): the joint map, units, health
limits and capabilities; no ROS, no port.

Units: position p in 0-1000 over 240 deg, 500 at the centre (protocol.py), so

    angle = direction * (p - 500) / K + offset,   K = 1000 / (240 deg in rad) = 238.7 / rad

(0.24 deg a unit); `offset` is the joint angle at the servo's centre (rad), `direction` +1
or -1 as the servo is mounted. A servo reports its position only: no speed, no load. The
driver's velocity is the difference of two ticks' positions over their time, and the
effort is none (capabilities).

What an LX-16A robot can have is fixed by its servos and a driver without a sensor board:
foot_force none, imu false, effort none, position measured, body_pose false. A config that
claims more is refused: the driver would announce sensors it never publishes.
"""
from __future__ import annotations

from dataclasses import dataclass
from importlib import resources
import math
from pathlib import Path
from typing import Dict, Mapping, Tuple, Union

from hexapod_description.robot import JOINT_NAMES
from hexapod_dynamixel.capabilities import Capabilities, parse_capabilities
import yaml

from . import protocol as P

UNITS_PER_RAD = P.POSITION_MAX / math.radians(P.RANGE_DEG)
CAPABILITIES = Capabilities(foot_force='none', imu=False, effort='none', position='measured',
                            body_pose=False)
# the servo's specified supply (Hiwonder LX-16A: 6-8.4 V, a 2S LiPo) and the temperature at
# which the driver goes safe: 5 deg C below the servo's own limit (TEMP_MAX_LIMIT, 85 deg C
# by default, where the servo unloads itself and so drops one joint alone), since the
# driver reads each servo's temperature only every 36 ticks (one reading a tick, in turn)
MAX_TEMPERATURE = 80.0
VOLTAGE_RANGE = (6.0, 8.4)
KEYS = ('robot', 'baudrate', 'max_temperature', 'voltage_range', 'capabilities', 'joints')


@dataclass(frozen=True)
class Servo:
    joint: str
    servo_id: int
    direction: int      # +1 or -1
    offset: float       # rad: the joint angle at the servo's centre (500)

    def to_position(self, angle: float) -> int:
        """The servo position (0-1000, clipped) for a joint angle (rad)."""
        p = P.CENTRE + self.direction * (angle - self.offset) * UNITS_PER_RAD
        return int(min(max(round(p), 0), P.POSITION_MAX))

    def to_angle(self, position: int) -> float:
        return self.direction * (position - P.CENTRE) / UNITS_PER_RAD + self.offset


@dataclass(frozen=True)
class Lx16aConfig:
    servos: Dict[str, Servo]        # by joint, JOINT_NAMES order
    baudrate: int = P.BAUDRATE
    max_temperature: float = MAX_TEMPERATURE    # deg C
    voltage_range: Tuple[float, float] = VOLTAGE_RANGE  # V
    capabilities: Capabilities = CAPABILITIES
    robot: str = ''                 # the robot file it drives ('' : the packaged robot.yaml)
    source: str = ''

    def ordered(self):
        return [self.servos[j] for j in JOINT_NAMES]

    def check_reach(self, limits: Mapping[str, Tuple[float, float]]) -> None:
        """Every joint's limits (rad) inside its servo's 240 deg: ValueError naming those
        that are not (a wrong offset, or a robot file the servos cannot reach)."""
        bad = []
        for j, s in self.servos.items():
            lo, hi = limits[j]
            ends = [P.CENTRE + s.direction * (a - s.offset) * UNITS_PER_RAD for a in (lo, hi)]
            if min(ends) < -0.5 or max(ends) > P.POSITION_MAX + 0.5:
                bad.append(f'{j} [{math.degrees(lo):.0f}, {math.degrees(hi):.0f}] deg -> '
                           f'positions {min(ends):.0f}..{max(ends):.0f}')
        if bad:
            raise ValueError(f'{self.source}: joint limits beyond the servo range 0-'
                             f'{P.POSITION_MAX}: ' + '; '.join(bad))


def servo_config_path(spec: Union[str, Path]) -> Path:
    """A path, or '' for the packaged data/servos_lx16a.yaml."""
    if str(spec):
        return Path(spec)
    return Path(str(resources.files('hexapod_lx16a') / 'data' / 'servos_lx16a.yaml'))


def _servo(joint: str, entry, where: str) -> Servo:
    if not isinstance(entry, Mapping) or set(entry) != {'id', 'direction', 'offset'}:
        raise ValueError(f'{where}: joints.{joint} must be {{id, direction, offset}}, got '
                         f'{entry!r}')
    sid, direction, offset = entry['id'], entry['direction'], entry['offset']
    if not isinstance(sid, int) or not 0 <= sid <= P.MAX_ID:
        raise ValueError(f'{where}: joints.{joint}.id {sid!r}: an integer 0-{P.MAX_ID}')
    if direction not in (1, -1):
        raise ValueError(f'{where}: joints.{joint}.direction {direction!r}: 1 or -1')
    if not isinstance(offset, (int, float)) or not math.isfinite(offset):
        raise ValueError(f'{where}: joints.{joint}.offset {offset!r}: finite rad')
    return Servo(joint, sid, int(direction), float(offset))


def parse_config(data, where: str = 'servo config') -> Lx16aConfig:
    """A servo config's mapping (module docstring), validated: ValueError naming the key."""
    if not isinstance(data, Mapping):
        raise ValueError(f'{where}: a mapping expected')
    unknown = set(data) - set(KEYS)
    if unknown:
        raise ValueError(f'{where}: unknown keys {sorted(unknown)}; known: {list(KEYS)}')
    joints = data.get('joints') or {}
    if not isinstance(joints, Mapping) or set(joints) != set(JOINT_NAMES):
        have = set(joints) if isinstance(joints, Mapping) else set()
        raise ValueError(f'{where}: joints must name the 18 joints; missing '
                         f'{sorted(set(JOINT_NAMES) - have)}, unknown '
                         f'{sorted(have - set(JOINT_NAMES))}')
    servos = {j: _servo(j, joints[j], where) for j in JOINT_NAMES}
    ids = [s.servo_id for s in servos.values()]
    if len(set(ids)) != len(ids):
        raise ValueError(f'{where}: servo ids used twice: '
                         f'{sorted({i for i in ids if ids.count(i) > 1})}')
    caps = parse_capabilities(data.get('capabilities', {}), where)
    if caps != CAPABILITIES:
        raise ValueError(f'{where}: capabilities {caps}: LX-16A servos without a sensor '
                         f'board have exactly {CAPABILITIES} (no load, no foot or IMU board)')
    baud = data.get('baudrate', P.BAUDRATE)
    temp = data.get('max_temperature', MAX_TEMPERATURE)
    volts = tuple(data.get('voltage_range', VOLTAGE_RANGE))
    if not isinstance(baud, int) or baud <= 0:
        raise ValueError(f'{where}: baudrate {baud!r}: a positive integer')
    if not isinstance(temp, (int, float)) or not 0 < temp < 150:
        raise ValueError(f'{where}: max_temperature {temp!r}: deg C, 0-150')
    if len(volts) != 2 or not all(isinstance(v, (int, float)) for v in volts) or \
            not 0 < volts[0] < volts[1]:
        raise ValueError(f'{where}: voltage_range {volts!r}: [min, max] V, 0 < min < max')
    return Lx16aConfig(servos, baud, float(temp), (float(volts[0]), float(volts[1])), caps,
                       str(data.get('robot', '') or ''), where)


def load_config(spec: Union[str, Path] = '') -> Lx16aConfig:
    """The servo config at `spec` (a path; '' : the packaged one)."""
    path = servo_config_path(spec)
    if not path.is_file():
        raise FileNotFoundError(f'servo config {path}: no such file')
    return parse_config(yaml.safe_load(path.read_text()), str(path))
