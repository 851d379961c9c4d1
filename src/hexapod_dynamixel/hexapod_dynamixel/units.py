"""Servo units <-> SI and the joint map of a servo config (servos.yaml); no ROS.

Units per model (models.py, from the e-Manual): joint angle = direction * (ticks - centre) /
ticks_per_rad + offset (X series and MX: 4096 ticks a turn, centre 2048; AX: 1024 over 300
deg, centre 512). Speed: the model's rpm per unit. Effort: X series, present current x 2.69 mA
x torque_per_amp (N m / A, servo config); AX/MX, present load / 1023 x stall_torque (N m,
servo config: the load is a fraction of the maximum torque).
"""
from __future__ import annotations

from dataclasses import dataclass
from importlib import resources
import math
from pathlib import Path
from typing import Any, Dict, Mapping, Optional, Tuple, Union

import yaml

from .capabilities import Capabilities, parse_capabilities
from .models import LOAD_FULL_SCALE, Model, model as find_model, MODELS

AMP_PER_UNIT = 2.69e-3      # XM430 present current unit (A) [e-Manual]
XM430 = MODELS['xm430_w350']
PROTOCOLS = (1.0, 2.0)


@dataclass(frozen=True)
class ServoMap:
    joint: str
    dxl_id: int
    direction: int      # +1 or -1
    offset: float       # rad: joint angle at the servo's centre
    model: Model = XM430

    def to_ticks(self, angle: float) -> int:
        m = self.model
        t = m.centre + self.direction * (angle - self.offset) * m.ticks_per_rad
        return int(min(max(round(t), 0), m.max_tick))

    def to_angle(self, ticks: int) -> float:
        return self.direction * (ticks - self.model.centre) / self.model.ticks_per_rad + \
            self.offset

    def velocity(self, raw: int) -> float:
        return self.direction * raw * self.model.rpm_per_unit * 2 * math.pi / 60

    def to_velocity_units(self, rad_s: float) -> int:
        return int(round(self.direction * rad_s * 60 / (2 * math.pi) /
                         self.model.rpm_per_unit))


@dataclass(frozen=True)
class ServoConfig:
    servos: Dict[str, ServoMap]
    torque_per_amp: float       # N m / A (current-reporting models)
    baudrate: int
    protocol: float = 2.0
    model: Model = XM430
    stall_torque: float = 0.0   # N m at 100 % load (load-reporting models)
    capabilities: Capabilities = Capabilities()
    robot: str = ''             # the robot file it drives ('' : the packaged robot.yaml)
    source: Optional[str] = None

    def effort(self, servo: ServoMap, raw: int) -> float:
        """Joint effort (N m) from the servo's present current or load (module docstring)."""
        if self.model.effort == 'current':
            return servo.direction * raw * AMP_PER_UNIT * self.torque_per_amp
        return servo.direction * raw / LOAD_FULL_SCALE * self.stall_torque

    def joint(self, servo: ServoMap, data: bytes) -> Tuple[float, float, float]:
        """(angle rad, speed rad/s, effort N m) of the joint from its servo's present block
        (the model's decode: ticks, speed and effort units; the driver's side)."""
        pos, vel, effort = servo.model.decode(data)
        return servo.to_angle(pos), servo.velocity(vel), self.effort(servo, effort)

    def effort_units(self, servo: ServoMap, tau: float) -> int:
        """The raw present current or load that reports `tau` (the emulator's side)."""
        if self.model.effort == 'current':
            return int(round(servo.direction * tau / self.torque_per_amp / AMP_PER_UNIT))
        return int(round(servo.direction * tau / self.stall_torque * LOAD_FULL_SCALE))


def joint_limits(robot) -> Dict[str, Tuple[float, float]]:
    """Every joint's (lower, upper) angle (rad) by name, from a robot file (RobotParams)."""
    from hexapod_description.robot import JOINT_SUFFIXES, LEGS
    return {f'{leg}_{j}': (robot.limits[j].lower, robot.limits[j].upper)
            for leg in LEGS for j in JOINT_SUFFIXES}


def _packaged(name: str) -> Path:
    return Path(str(resources.files('hexapod_dynamixel') / 'data' / name))


def default_servo_config() -> Path:
    """The packaged servos.yaml."""
    return _packaged('servos.yaml')


def servo_config_path(spec: Union[str, Path]) -> Path:
    """A servo config: a path, or a packaged one by name (`phantomx`: data/servos_phantomx.yaml;
    '' : the packaged servos.yaml)."""
    text = str(spec)
    if not text:
        return default_servo_config()
    if '/' not in text and not text.endswith('.yaml'):
        packaged = _packaged(f'servos_{text}.yaml')
        if not packaged.is_file():
            raise ValueError(f'servo config {text!r}: no such packaged config (a path, or '
                             f'the name of data/servos_<name>.yaml)')
        return packaged
    return Path(text)


def load_servo_config(path: Union[str, Path, Mapping]) -> ServoConfig:
    """servos.yaml: {protocol, model, baudrate, torque_per_amp | stall_torque, capabilities,
    robot, joints: {name: {id, direction, offset}}}; ValueError naming the bad key."""
    source = None
    if isinstance(path, Mapping):
        data: Mapping[str, Any] = path
    else:
        p = servo_config_path(path)
        source = str(p)
        data = yaml.safe_load(p.read_text())
        if not isinstance(data, Mapping):
            raise ValueError(f'servo config {p}: not a YAML mapping')
    m, protocol = _model_and_protocol(data)
    servos = _joints(data.get('joints') or {}, m)
    stall = float(data.get('stall_torque', 0.0))
    if m.effort == 'load' and not stall > 0:
        raise ValueError(f'servo config: stall_torque (N m at 100 % load) is needed for '
                         f'{m.name}, which reports its load')
    return ServoConfig(servos, float(data.get('torque_per_amp', 1.7)),
                       int(data.get('baudrate', 1_000_000)), protocol, m, stall,
                       parse_capabilities(data.get('capabilities') or {}, 'servo config'),
                       str(data.get('robot', '') or ''), source)


def _model_and_protocol(data: Mapping[str, Any]):
    try:
        m = find_model(str(data.get('model', XM430.name)))
    except ValueError as e:
        raise ValueError(f'servo config: model: {e}') from None
    protocol = data.get('protocol', m.protocol)
    if protocol not in PROTOCOLS:
        raise ValueError(f'servo config: protocol must be one of {PROTOCOLS}, got {protocol!r}')
    if float(protocol) != m.protocol:
        raise ValueError(f'servo config: protocol {protocol} but model {m.name} speaks '
                         f'Protocol {m.protocol} (its control table here)')
    return m, float(protocol)


def _joints(joints: Mapping[str, Any], m: Model) -> Dict[str, ServoMap]:
    servos: Dict[str, ServoMap] = {}
    ids = set()
    for name, j in joints.items():
        try:
            sm = ServoMap(name, int(j['id']), int(j.get('direction', 1)),
                          float(j.get('offset', 0.0)), m)
        except (KeyError, TypeError, ValueError) as e:
            raise ValueError(f'servo config: joint {name}: {e}') from None
        if sm.direction not in (1, -1) or not 0 <= sm.dxl_id < 253 or sm.dxl_id in ids:
            raise ValueError(f'servo config: joint {name}: bad or repeated id / direction')
        ids.add(sm.dxl_id)
        servos[name] = sm
    return servos
