"""Servo units <-> SI for X-series Dynamixels (Protocol 2.0) and the joint map; no ROS.

Position: 4096 ticks per turn, 2048 at the servo's centre. Velocity: 0.229 rpm per unit.
Current: 2.69 mA per unit (XM430); effort = current x torque_per_amp (servo YAML).
joint angle = direction * (ticks - 2048) * 2 pi / 4096 + offset.
"""
from __future__ import annotations

from dataclasses import dataclass
from importlib import resources
import math
from pathlib import Path
from typing import Dict, Mapping, Union

import yaml

TICKS_PER_RAD = 4096 / (2 * math.pi)
RPM_PER_UNIT = 0.229
AMP_PER_UNIT = 2.69e-3


@dataclass(frozen=True)
class ServoMap:
    joint: str
    dxl_id: int
    direction: int      # +1 or -1
    offset: float       # rad: joint angle at the servo's centre

    def to_ticks(self, angle: float) -> int:
        t = 2048 + self.direction * (angle - self.offset) * TICKS_PER_RAD
        return int(min(max(round(t), 0), 4095))

    def to_angle(self, ticks: int) -> float:
        return self.direction * (ticks - 2048) / TICKS_PER_RAD + self.offset

    def velocity(self, raw: int) -> float:
        return self.direction * raw * RPM_PER_UNIT * 2 * math.pi / 60

    def to_velocity_units(self, rad_s: float) -> int:
        return int(round(self.direction * rad_s * 60 / (2 * math.pi) / RPM_PER_UNIT))


@dataclass(frozen=True)
class ServoConfig:
    servos: Dict[str, ServoMap]
    torque_per_amp: float
    baudrate: int


def default_servo_config() -> Path:
    """The packaged servos.yaml."""
    return Path(str(resources.files('hexapod_dynamixel') / 'data' / 'servos.yaml'))


def load_servo_config(path: Union[str, Path, Mapping]) -> ServoConfig:
    """servos.yaml: {baudrate, torque_per_amp, joints: {name: {id, direction, offset}}}."""
    data = path if isinstance(path, Mapping) else yaml.safe_load(Path(path).read_text())
    joints = data.get('joints') or {}
    servos = {}
    ids = set()
    for name, j in joints.items():
        try:
            sm = ServoMap(name, int(j['id']), int(j.get('direction', 1)),
                          float(j.get('offset', 0.0)))
        except (KeyError, TypeError, ValueError) as e:
            raise ValueError(f'servo config: joint {name}: {e}') from None
        if sm.direction not in (1, -1) or not 0 <= sm.dxl_id < 253 or sm.dxl_id in ids:
            raise ValueError(f'servo config: joint {name}: bad or repeated id / direction')
        ids.add(sm.dxl_id)
        servos[name] = sm
    return ServoConfig(servos, float(data.get('torque_per_amp', 1.7)),
                       int(data.get('baudrate', 1_000_000)))
