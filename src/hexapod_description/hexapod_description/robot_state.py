"""The robot's transforms from its URDF and its joint positions, as robot_state_publisher
computes them; no ROS.

A URDF joint places its child link in its parent link: the fixed origin (xyz, then roll-pitch-
yaw about the fixed x, y, z axes, R = Rz(yaw) Ry(pitch) Rx(roll)), then, for a revolute joint,
the rotation by its position q about its axis (in the child frame):

    T_parent_child(q) = Trans(xyz) Rot(rpy) Rot(axis, q)

Fixed joints give the static transforms (/tf_static), the others one transform per position
(/tf). Rotations are unit quaternions (w, x, y, z), MuJoCo's order; a ROS message takes x, y, z,
w.
"""
from __future__ import annotations

from dataclasses import dataclass
import math
from typing import Dict, List, Mapping, Sequence, Tuple
import xml.etree.ElementTree as ET

import numpy as np

MOVING = ('revolute', 'continuous')


def quat_mul(a: Sequence[float], b: Sequence[float]) -> np.ndarray:
    """Hamilton product a b of (w, x, y, z) quaternions."""
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    return np.array([aw * bw - ax * bx - ay * by - az * bz,
                     aw * bx + ax * bw + ay * bz - az * by,
                     aw * by - ax * bz + ay * bw + az * bx,
                     aw * bz + ax * by - ay * bx + az * bw])


def quat_rotate(q: Sequence[float], v: Sequence[float]) -> np.ndarray:
    """The vector v rotated by the unit quaternion q (w, x, y, z)."""
    w, x, y, z = q
    u = np.array([x, y, z])
    v = np.asarray(v, dtype=float)
    return v + 2.0 * np.cross(u, np.cross(u, v) + w * v)


def rpy_quat(roll: float, pitch: float, yaw: float) -> np.ndarray:
    """Rz(yaw) Ry(pitch) Rx(roll) as a quaternion (URDF's origin rpy)."""
    cr, sr = math.cos(roll / 2), math.sin(roll / 2)
    cp, sp = math.cos(pitch / 2), math.sin(pitch / 2)
    cy, sy = math.cos(yaw / 2), math.sin(yaw / 2)
    return np.array([cr * cp * cy + sr * sp * sy, sr * cp * cy - cr * sp * sy,
                     cr * sp * cy + sr * cp * sy, cr * cp * sy - sr * sp * cy])


def quat_to_rpy(q: np.ndarray) -> np.ndarray:
    """(..., 4) quaternions w x y z -> (..., 3) roll, pitch, yaw (rad), ZYX convention: the
    inverse of rpy_quat."""
    q = np.asarray(q, float)
    w, x, y, z = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    roll = np.arctan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y))
    pitch = np.arcsin(np.clip(2 * (w * y - z * x), -1.0, 1.0))
    yaw = np.arctan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
    return np.stack([roll, pitch, yaw], axis=-1)


def tilt(q: np.ndarray) -> np.ndarray:
    """(..., 4) quaternions w x y z -> angle between the body z axis and the world z axis
    (rad, 0 upright, > pi/2 upside down): arccos of R[2, 2] = 1 - 2 (x^2 + y^2)."""
    q = np.asarray(q, float)
    r22 = 1.0 - 2.0 * (q[..., 1] ** 2 + q[..., 2] ** 2) / np.sum(q * q, axis=-1)
    return np.arccos(np.clip(r22, -1.0, 1.0))


def axis_angle_quat(axis: Sequence[float], angle: float) -> np.ndarray:
    """The rotation by `angle` about the unit vector `axis`."""
    s = math.sin(angle / 2)
    return np.array([math.cos(angle / 2), axis[0] * s, axis[1] * s, axis[2] * s])


@dataclass(frozen=True)
class Transform:
    """The pose of `child` in `parent`: translation (m) and rotation (w, x, y, z)."""

    parent: str
    child: str
    translation: np.ndarray
    rotation: np.ndarray

    def then(self, other: 'Transform') -> 'Transform':
        """self * other: other's child in self's parent (other.parent must be self.child)."""
        if other.parent != self.child:
            raise ValueError(f'cannot chain {self.parent}->{self.child} with '
                             f'{other.parent}->{other.child}')
        return Transform(self.parent, other.child,
                         self.translation + quat_rotate(self.rotation, other.translation),
                         quat_mul(self.rotation, other.rotation))


@dataclass(frozen=True)
class UrdfJoint:
    name: str
    type: str
    parent: str
    child: str
    xyz: Tuple[float, float, float]
    rpy: Tuple[float, float, float]
    axis: Tuple[float, float, float] = (1.0, 0.0, 0.0)

    def transform(self, q: float = 0.0) -> Transform:
        """T_parent_child(q) (module docstring)."""
        rot = rpy_quat(*self.rpy)
        if self.type in MOVING:
            rot = quat_mul(rot, axis_angle_quat(self.axis, q))
        return Transform(self.parent, self.child, np.array(self.xyz, dtype=float), rot)


def _floats(text: str | None, default: Tuple[float, float, float], where: str
            ) -> Tuple[float, float, float]:
    if text is None:
        return default
    try:
        v = tuple(float(x) for x in text.split())
    except ValueError:
        v = ()
    if len(v) != 3 or not all(math.isfinite(x) for x in v):
        raise ValueError(f'URDF {where}: expected three finite numbers, got {text!r}')
    return v  # type: ignore[return-value]


def urdf_joints(urdf: str) -> Tuple[UrdfJoint, ...]:
    """The joints of a URDF (ValueError naming what is wrong: a joint type other than fixed,
    revolute or continuous, a missing parent or child, a bad number, a zero axis)."""
    try:
        root = ET.fromstring(urdf)
    except ET.ParseError as e:
        raise ValueError(f'URDF is not XML: {e}') from None
    links = {el.get('name') for el in root.findall('link')}
    out = []
    for el in root.findall('joint'):
        name, jtype = el.get('name', ''), el.get('type', '')
        if jtype not in ('fixed',) + MOVING:
            raise ValueError(f'URDF joint {name!r}: type {jtype!r} is not fixed, revolute or '
                             'continuous')
        ends = {}
        for end in ('parent', 'child'):
            e = el.find(end)
            ends[end] = e.get('link') if e is not None else None
            if ends[end] not in links:
                raise ValueError(f'URDF joint {name!r}: {end} link {ends[end]!r} is not a link')
        origin = el.find('origin')
        xyz = _floats(origin.get('xyz') if origin is not None else None, (0.0, 0.0, 0.0),
                      f'joint {name!r} origin xyz')
        rpy = _floats(origin.get('rpy') if origin is not None else None, (0.0, 0.0, 0.0),
                      f'joint {name!r} origin rpy')
        axis_el = el.find('axis')
        axis = _floats(axis_el.get('xyz') if axis_el is not None else None, (1.0, 0.0, 0.0),
                       f'joint {name!r} axis')
        norm = math.sqrt(sum(a * a for a in axis))
        if jtype in MOVING and norm == 0.0:
            raise ValueError(f'URDF joint {name!r}: zero axis')
        axis = tuple(a / norm for a in axis) if norm else axis
        out.append(UrdfJoint(name, jtype, ends['parent'], ends['child'], xyz, rpy, axis))
    return tuple(out)


class RobotStateModel:
    """robot_state_publisher's computation: the static transforms of the fixed joints and, for
    given joint positions, the transforms of the moving ones."""

    def __init__(self, urdf: str) -> None:
        self.joints = urdf_joints(urdf)
        self.moving: Dict[str, UrdfJoint] = {j.name: j for j in self.joints if j.type in MOVING}
        self.fixed: Tuple[UrdfJoint, ...] = tuple(j for j in self.joints if j.type == 'fixed')
        children = [j.child for j in self.joints]
        if len(set(children)) != len(children):
            raise ValueError('URDF: a link is the child of two joints')
        self.root = next((j.parent for j in self.joints if j.parent not in children), None)

    def static_transforms(self) -> List[Transform]:
        return [j.transform() for j in self.fixed]

    def transforms(self, positions: Mapping[str, float]) -> List[Transform]:
        """One transform per moving joint named in `positions` with a finite position (a
        robot_state_publisher skips the joints a JointState does not name); in URDF order."""
        out = []
        for name, joint in self.moving.items():
            q = positions.get(name)
            if q is not None and math.isfinite(q):
                out.append(joint.transform(float(q)))
        return out

    def link_poses(self, positions: Mapping[str, float], base: Transform | None = None
                   ) -> Dict[str, Transform]:
        """Every link's pose in the root link (or in base.parent, given the root's pose
        `base`), the chain of static and joint transforms composed, as a TF listener would."""
        edges = {t.child: t for t in self.static_transforms() + self.transforms(positions)}
        root = self.root if base is None else base.parent
        poses: Dict[str, Transform] = {}
        if base is not None:
            poses[base.child] = base
        elif self.root is not None:
            poses[self.root] = Transform(self.root, self.root, np.zeros(3),
                                         np.array([1.0, 0.0, 0.0, 0.0]))

        def pose(link: str) -> Transform | None:
            if link not in poses:
                edge = edges.get(link)
                if edge is None:
                    return None
                parent = pose(edge.parent)
                if parent is None:
                    return None
                poses[link] = parent.then(edge)
            return poses[link]
        for link in edges:
            pose(link)
        return {k: v for k, v in poses.items() if v.parent == root}
