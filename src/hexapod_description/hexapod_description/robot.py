"""The robot's parameters (robot.yaml) as typed, validated data; no ROS, no MuJoCo.

Everything that needs a dimension or a mass (MJCF, URDF, kinematics, controllers) reads it
from here, so that robot.yaml stays the single source of truth.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from importlib import resources
import math
from pathlib import Path
from typing import Any, Dict, Mapping, Optional, Sequence, Tuple, Union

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
    """A position servo (robot.yaml `servo`, the ideal one, and `servo_models`)."""

    kp: float               # N m/rad
    kv: float               # N m s/rad
    torque_limit: float     # N m, at rest
    damping: float          # N m s/rad, the joint's
    armature: float         # kg m^2
    frictionloss: float     # N m
    no_load_speed: float = 0.0   # rad/s; the torque limit falls to 0 there (0: no limit)
    resolution: float = 0.0      # rad, the encoder's step (0: exact)
    effort_resolution: float = 0.0   # N m, the reported torque's step (0: exact)

    def torque_range(self, velocity: np.ndarray) -> Tuple[np.ndarray, np.ndarray]:
        """(lowest, highest) torque at joint `velocity`: a DC motor's line, the limit falling
        from torque_limit at rest to 0 at no_load_speed in the direction of motion (braking
        keeps the whole limit)."""
        if not self.no_load_speed:
            full = np.full(np.shape(velocity), self.torque_limit)
            return -full, full
        r = np.asarray(velocity) / self.no_load_speed
        return (-self.torque_limit * np.clip(1.0 + r, 0.0, 1.0),
                self.torque_limit * np.clip(1.0 - r, 0.0, 1.0))


SERVO_KEYS = ('kp', 'kv', 'torque_limit', 'damping', 'armature', 'frictionloss')
SERVO_MODEL_KEYS = ('no_load_speed', 'resolution', 'effort_resolution')  # servo_models' own
IDEAL_SERVO = 'ideal'       # robot.yaml's `servo`: Table 1's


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
    servo_models: Dict[str, Servo] = field(default_factory=dict)   # by name, 'ideal' too
    source: Optional[Path] = None

    def servo_model(self, name: str) -> Servo:
        """A servo model by name (ValueError naming the known ones)."""
        if name not in self.servo_models:
            raise ValueError(f'unknown servo model {name!r}; this robot has '
                             f'{", ".join(self.servo_models)}')
        return self.servo_models[name]

    @property
    def leg_mass(self) -> float:
        return self.coxa.mass + self.femur.mass + self.tibia.mass

    @property
    def total_mass(self) -> float:
        return self.body_mass + len(LEGS) * self.leg_mass

    def payload_limit(self, servo: Servo, mass_scale: float = 1.0) -> float:
        """The largest payload (kg) on the torso the standing robot holds on a tripod: each
        of three feet carries a third of the weight, the femur's servo (CTr) holds it at the
        foot's horizontal distance (standing_reach - coxa length) within its torque limit."""
        lever = self.standing_reach - self.coxa.length
        gravity = abs(float(self.sim.get('gravity', -9.81)))
        return 3.0 * servo.torque_limit / (gravity * lever) - mass_scale * self.total_mass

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
        servo=_servo(servo, 'servo'),
        servo_models=_servo_models(data),
        standing_reach=_num(standing, 'foot_reach', 'standing'),
        standing_height=_num(standing, 'foot_height', 'standing', positive=False),
        sim=dict(data.get('simulation') or {}),
        source=source,
    )


def _servo(d: Mapping[str, Any], where: str, extra: Sequence[str] = ()) -> Servo:
    """A servo section: kp, torque_limit > 0, the rest >= 0."""
    known = set(SERVO_KEYS) | set(extra)
    unknown = sorted(set(d) - known)
    if unknown:
        raise ValueError(f'robot parameters: {where}.{unknown[0]}: unknown key; known: '
                         f'{", ".join(sorted(known))}')
    values = {}
    for k in (*SERVO_KEYS, *extra):
        v = _num(d, k, where, positive=k in ('kp', 'torque_limit'))
        if v < 0:
            raise ValueError(f'robot parameters: {where}.{k} must be >= 0, got {v!r}')
        values[k] = v
    return Servo(**values)


def _servo_models(data: Mapping[str, Any]) -> Dict[str, Servo]:
    models = {IDEAL_SERVO: _servo(_section(data, 'servo'), 'servo')}
    named = data.get('servo_models') or {}
    if not isinstance(named, Mapping):
        raise ValueError('robot parameters: servo_models must be a mapping of name: servo')
    for name, sec in named.items():
        if name == IDEAL_SERVO or not isinstance(sec, Mapping):
            raise ValueError(f'robot parameters: servo_models.{name}: must be a servo section '
                             f'(and not named {IDEAL_SERVO}: that is `servo`)')
        models[name] = _servo(sec, f'servo_models.{name}', SERVO_MODEL_KEYS)
    return models


def default_robot_path() -> Path:
    """robot.yaml shipped with the package."""
    return Path(str(resources.files('hexapod_description') / 'data' / 'robot.yaml'))


_CACHE: Dict[str, RobotParams] = {}


def robot_path(path: Union[str, Path, None] = None) -> Path:
    """A robot file: a path, or a shipped robot by name (`phantomx`: data/phantomx.yaml);
    None: the packaged robot.yaml."""
    if path is None or str(path) in ('', 'hexapod'):
        return default_robot_path()
    text = str(path)
    if '/' not in text and not text.endswith(('.yaml', '.yml')):
        return default_robot_path().with_name(f'{text}.yaml')
    return Path(text)


def _read_robot_yaml(p: Path, seen: Tuple[Path, ...] = ()) -> Dict[str, Any]:
    """A robot file's mapping; `base: FILE` (a name or a path beside it) is read first and
    each top-level section of this file replaces the base's (one source per number: a robot
    that differs in its legs keeps the base's servo models and simulation)."""
    if not p.is_file():
        raise FileNotFoundError(f'robot parameter file not found: {p}')
    with open(p) as f:
        data = yaml.safe_load(f)
    if not isinstance(data, Mapping):
        raise ValueError(f'robot parameters: {p} is not a YAML mapping')
    base = data.get('base')
    if base is None:
        return dict(data)
    b = robot_path(base)
    b = b if b.is_absolute() or b.parent == default_robot_path().parent else p.parent / b
    if b.resolve() in seen or b.resolve() == p.resolve():
        raise ValueError(f'robot parameters: {p}: base {base!r} makes a cycle')
    merged = _read_robot_yaml(b, seen + (p.resolve(),))
    merged.update({k: v for k, v in data.items() if k != 'base'})
    return merged


def load_robot(path: Union[str, Path, None] = None) -> RobotParams:
    """Load and validate a robot file (robot_path: a path, a shipped name; the packaged
    robot.yaml when None)."""
    p = robot_path(path)
    key = str(p.resolve())
    if key not in _CACHE:
        _CACHE[key] = parse_robot(_read_robot_yaml(p), source=p)
    return _CACHE[key]
