"""The robot's parameters (robot.yaml) as typed, validated data; no ROS, no MuJoCo.

Everything that needs a dimension or a mass (MJCF, URDF, kinematics, controllers) reads it
from here, so that robot.yaml stays the single source of truth.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from importlib import resources
import math
from pathlib import Path
from typing import Any, Dict, Mapping, Optional, Tuple, Union

import numpy as np
import yaml

LEGS: Tuple[str, ...] = ('lf', 'lm', 'lr', 'rf', 'rm', 'rr')
# a leg's planned phase (the values of hexapod_msgs/LegTarget SWING and STANCE)
SWING, STANCE = 0, 1
TRIPODS: Tuple[Tuple[str, ...], Tuple[str, ...]] = (('lf', 'rm', 'lr'), ('rf', 'lm', 'rr'))
JOINT_SUFFIXES: Tuple[str, ...] = ('tc', 'ctr', 'fti')
JOINT_NAMES: Tuple[str, ...] = tuple(f'{leg}_{j}' for leg in LEGS for j in JOINT_SUFFIXES)
# the robot's pose at the start of a run -> the name of its MJCF keyframe (mjcf.py)
START_POSES: Dict[str, str] = {'standing': 'stand', 'lying': 'lie'}


def physics_substeps(control_period: float, physics_dt: float) -> int:
    """Physics steps per control tick: the period must be a whole multiple (> 0) of the
    physics step (ValueError otherwise)."""
    n = control_period / physics_dt if physics_dt > 0 else float('nan')
    if not (control_period > 0 and physics_dt > 0) or abs(n - round(n)) > 1e-6 * max(1.0, n) \
            or round(n) < 1:
        raise ValueError(f'control period {control_period:g} s is not a positive multiple '
                         f'of the physics step {physics_dt:g} s')
    return int(round(n))


def leg_joint_names(leg: str) -> Tuple[str, str, str]:
    """The TC, CTr and FTi joint names of one leg."""
    check_leg(leg)
    return (f'{leg}_tc', f'{leg}_ctr', f'{leg}_fti')


def check_leg(leg: str) -> str:
    if leg not in LEGS:
        raise ValueError(f'unknown leg {leg!r}; legs are {" ".join(LEGS)}')
    return leg


@dataclass(frozen=True)
class Segment:
    length: float
    radius: float
    mass: float


@dataclass(frozen=True)
class JointLimit:
    lower: float
    upper: float


@dataclass(frozen=True)
class Servo:
    kp: float
    kv: float
    torque_limit: float
    damping: float
    armature: float
    frictionloss: float


@dataclass(frozen=True)
class RobotParams:
    """Parsed robot.yaml. Lengths in m, masses in kg, angles in rad."""

    body_radius: float
    body_thickness: float
    body_mass: float
    mount_angles: Dict[str, float]
    mount_height: float
    coxa: Segment
    femur: Segment
    tibia: Segment
    foot_radius: float
    foot_friction: Tuple[float, float, float]
    limits: Dict[str, JointLimit]
    servo: Servo
    standing_reach: float
    standing_height: float
    sim: Dict[str, Any] = field(default_factory=dict)
    source: Optional[Path] = None

    @property
    def leg_mass(self) -> float:
        return self.coxa.mass + self.femur.mass + self.tibia.mass

    @property
    def total_mass(self) -> float:
        return self.body_mass + len(LEGS) * self.leg_mass

    def mount_position(self, leg: str) -> np.ndarray:
        """TC joint position in base_link (m)."""
        a = self.mount_angles[check_leg(leg)]
        return np.array([self.body_radius * math.cos(a), self.body_radius * math.sin(a),
                         self.mount_height])

    def standing_foot(self, leg: str) -> np.ndarray:
        """Nominal standing foot-tip position in base_link (m)."""
        a = self.mount_angles[check_leg(leg)]
        return self.mount_position(leg) + np.array(
            [self.standing_reach * math.cos(a), self.standing_reach * math.sin(a),
             self.standing_height])

    def lying_foot(self, leg: str) -> np.ndarray:
        """Foot-tip position in base_link (m) of the robot lying on its belly: above its
        standing foothold, on the ground the torso rests on."""
        return np.array([*self.standing_foot(leg)[:2],
                         -self.body_thickness / 2 + self.foot_radius])

    @property
    def lying_body_height(self) -> float:
        """Torso (base_link) height above flat ground when it lies on its belly (m)."""
        return self.body_thickness / 2

    @property
    def standing_body_height(self) -> float:
        """Torso (base_link) height above flat ground in the standing posture (m)."""
        return -(self.mount_height + self.standing_height) + self.foot_radius


def _num(d: Mapping[str, Any], key: str, where: str, positive: bool = True) -> float:
    if key not in d:
        raise ValueError(f'robot parameters: missing {where}.{key}')
    v = d[key]
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
        raise ValueError(f'robot parameters: {where}.{key} must be a finite number, got {v!r}')
    if positive and v <= 0:
        raise ValueError(f'robot parameters: {where}.{key} must be > 0, got {v!r}')
    return float(v)


def _section(d: Mapping[str, Any], key: str, where: str = '') -> Mapping[str, Any]:
    v = d.get(key)
    if not isinstance(v, Mapping):
        raise ValueError(f'robot parameters: missing section {where}{key}')
    return v


def parse_robot(data: Mapping[str, Any], source: Optional[Path] = None) -> RobotParams:
    """Validate a robot.yaml mapping and return RobotParams; ValueError names the bad key."""
    body = _section(data, 'body')
    leg = _section(data, 'leg')
    foot = _section(data, 'foot')
    joints = _section(data, 'joints')
    servo = _section(data, 'servo')
    standing = _section(data, 'standing')
    mounts = _section(body, 'mount_angles', 'body.')
    if set(mounts) != set(LEGS):
        raise ValueError(f'robot parameters: body.mount_angles must name exactly {LEGS}')
    segs = {}
    for name in ('coxa', 'femur', 'tibia'):
        s = _section(leg, name, 'leg.')
        segs[name] = Segment(*(_num(s, k, f'leg.{name}') for k in ('length', 'radius', 'mass')))
    limits = {}
    for j in JOINT_SUFFIXES:
        lim = _section(joints, j, 'joints.')
        lo = _num(lim, 'lower', f'joints.{j}', positive=False)
        hi = _num(lim, 'upper', f'joints.{j}', positive=False)
        if not lo < hi:
            raise ValueError(f'robot parameters: joints.{j}: lower must be < upper')
        limits[j] = JointLimit(lo, hi)
    friction = foot.get('friction')
    if (not isinstance(friction, (list, tuple)) or len(friction) != 3
            or not all(isinstance(f, (int, float)) and f >= 0 for f in friction)):
        raise ValueError('robot parameters: foot.friction must be 3 non-negative numbers')
    return RobotParams(
        body_radius=_num(body, 'radius', 'body'),
        body_thickness=_num(body, 'thickness', 'body'),
        body_mass=_num(body, 'mass', 'body'),
        mount_angles={k: math.radians(_num(mounts, k, 'body.mount_angles', positive=False))
                      for k in LEGS},
        mount_height=_num(body, 'mount_height', 'body', positive=False),
        coxa=segs['coxa'], femur=segs['femur'], tibia=segs['tibia'],
        foot_radius=_num(foot, 'radius', 'foot'),
        foot_friction=tuple(float(f) for f in friction),
        limits=limits,
        servo=Servo(*(_num(servo, k, 'servo') for k in
                      ('kp', 'kv', 'torque_limit', 'damping', 'armature', 'frictionloss'))),
        standing_reach=_num(standing, 'foot_reach', 'standing'),
        standing_height=_num(standing, 'foot_height', 'standing', positive=False),
        sim=dict(data.get('simulation') or {}),
        source=source,
    )


def default_robot_path() -> Path:
    """robot.yaml shipped with the package."""
    return Path(str(resources.files('hexapod_description') / 'data' / 'robot.yaml'))


_CACHE: Dict[str, RobotParams] = {}


def load_robot(path: Union[str, Path, None] = None) -> RobotParams:
    """Load and validate robot.yaml (the packaged one when path is None)."""
    p = Path(path) if path is not None else default_robot_path()
    key = str(p.resolve())
    if key not in _CACHE:
        if not p.is_file():
            raise FileNotFoundError(f'robot parameter file not found: {p}')
        with open(p) as f:
            data = yaml.safe_load(f)
        if not isinstance(data, Mapping):
            raise ValueError(f'robot parameters: {p} is not a YAML mapping')
        _CACHE[key] = parse_robot(data, source=p)
    return _CACHE[key]
