"""Body posture control (beyond the paper: its future work, "the torso posture control when
the hexapod navigates across different slopes"); no ROS.

The paper's controller has no body height or attitude regulation: an early touchdown keeps
the foot where it touched, so when the ground rises under the feet (or a foot slides off an
edge) the torso sinks onto its legs, and a tilt the reflexes latched stays (docs/posture.md).
This module closes those loops from what a real robot knows, never the simulator's ground
truth: the joint states, the foot forces and the IMU.

Walk plane. The feet in contact (normal load above plane_load), at their
positions p_i = FK(q_i) in base_link, fit the plane z = a x + b y + c by least squares (as
OpenSHC's walk plane, over the stance tips). The body's clearance above it, along its
normal, and the body's tilt relative to it (ZYX roll and pitch, small-angle exact for a
plane seen from a tilted body) are

    h = -c / sqrt(1 + a^2 + b^2),   pitch_rel = atan(a),   roll_rel = -atan(b)    (P1)

Body twist. The controller commands a velocity of the torso relative to its stance feet: a
rise rate v_z along base_link z and a rotation rate w = (w_x, w_y, w_z), proportional to the
errors, each clamped to its rate limit:

    v_z = clamp(k_h (h_ref - h), +-max_height_rate)                                (P2)
    w_x = clamp(k_l (roll_ref - roll), +-max_tilt_rate)                            (P3)
    w_y = clamp(k_l (pitch_ref - pitch), +-max_tilt_rate)
    w_z = clamp(k_l (yaw_ref - yaw), +-max_tilt_rate),   yaw <- yaw + w_z dt

with roll, pitch the torso's attitude from /imu (gravity-referenced), yaw its rotation over
its footprint (integrated from w_z: the stance feet do not slip), h_ref the standing
clearance plus the commanded height offset (plus stride adaptation's rise, adaptation.py
A4), and the attitude reference the commanded pose
(level without one), bounded to within max_tilt of the walk plane's own tilt
(roll_t = roll - roll_rel, pitch_t = pitch - pitch_rel), so that on a slope steeper than
max_tilt the torso follows the ground beyond it rather than folding its legs:

    roll_ref = clamp(roll_cmd, roll_t - max_tilt, roll_t + max_tilt)   (pitch alike) (P4)

A body pose command (BodyPose: height, roll, pitch, yaw offsets) sets the references; one
beyond POSE_BOUNDS, or whose standing feet a leg cannot reach, is refused (body.py).

A foot standing on the ground, fixed in the world, moves in base_link at

    v_foot(p) = -(v_z e_z + w x p)                                                 (P5)

The planner moves every stance foot at v_foot (on top of the walk's stance velocity, eq. 5),
so the stance legs carry the torso by (v_z, w), and adds v_foot to every target's stance
velocity, so that a foot a leg holds where it touched (an early touchdown) follows as well.
A swing ends on the walk plane (the foothold's z is the plane's at its x, y when the swing
starts, then moved with v_foot like the ground it will land on), so that a raised or tilted
torso puts its feet down where the ground is.

Why velocities and not a body pose offset applied to the targets: the reflex re-references
every foot at its touchdown, so any offset of the nominal is latched away within a step (the
nominal moves, the touched-down foot stays) and an integrator on it winds up; only the motion
of the stance feet moves the torso. Why not anchor each stance foot at the nominal depth
(hexapod_ws's fix of the same sinking): that undoes the reflex (a foot on a block would push
down to the nominal depth, the paper's case 1); here the reflex keeps its foothold and the
torso moves instead. With fewer than three feet in contact, or three nearly in a line, there
is no walk plane: v_z is 0, the footholds stay at the planner's, and levelling (P3) still
acts with a level reference.
"""
from __future__ import annotations

from dataclasses import dataclass
from itertools import combinations
import math
from typing import Optional, Sequence, Tuple

from hexapod_description.parameters import check_bounds
from hexapod_description.robot_state import quat_to_rpy
import numpy as np

Plane = Tuple[float, float, float]      # (a, b, c) of z = a x + b y + c, base_link


@dataclass(frozen=True)
class PostureParams:
    """Gains (1/s), rate limits (m/s, rad/s), the tilt bound (rad), the smallest walk-plane
    triangle (m^2) and the load (N) from which a foot counts as standing on the ground, of
    (P1)-(P4); a gain of 0 turns that loop off. plane_load is below the reflex's touchdown
    threshold: a standing foot the others unload (the third of a tripod, on a step) still
    says where the ground is."""

    height_gain: float = 2.0
    level_gain: float = 2.0
    max_height_rate: float = 0.03
    max_tilt_rate: float = 0.3
    max_tilt: float = 0.21
    min_plane_area: float = 1e-3
    plane_load: float = 0.3

    def validate(self) -> 'PostureParams':
        return check_bounds(self, BOUNDS)


# the range of each parameter (the node's descriptors and the experiment's `posture:` section)
BOUNDS = dict(height_gain=(0.0, 20.0), level_gain=(0.0, 20.0), max_height_rate=(1e-4, 0.5),
              max_tilt_rate=(1e-4, 5.0), max_tilt=(0.0, 0.6), min_plane_area=(1e-6, 0.1),
              plane_load=(0.0, 100.0))


@dataclass(frozen=True)
class BodyTwist:
    """The torso's commanded velocity relative to its stance feet: rise rate (m/s) and roll
    and pitch rates (rad/s), base_link."""

    vz: float = 0.0
    wx: float = 0.0
    wy: float = 0.0
    wz: float = 0.0

    def foot_velocity(self, p: np.ndarray) -> np.ndarray:
        """(P5): the velocity in base_link of a foot fixed in the world at p."""
        w = np.array([self.wx, self.wy, self.wz])
        return -(np.array([0.0, 0.0, self.vz]) + np.cross(w, np.asarray(p, float)))


@dataclass(frozen=True)
class BodyPose:
    """A commanded offset of the torso over its feet: height (m), roll, pitch, yaw (rad)."""

    height: float = 0.0
    roll: float = 0.0
    pitch: float = 0.0
    yaw: float = 0.0

    def problem(self) -> str:
        """Why this pose is refused ('' when it is not): a non-finite value or one beyond
        POSE_BOUNDS."""
        for name, bound in POSE_BOUNDS.items():
            v = getattr(self, name)
            if not math.isfinite(v):
                return f'{name} is not finite'
            if abs(v) > bound:
                return f'{name} {v:g} beyond +-{bound:g}'
        return ''

    def rotation(self) -> np.ndarray:
        """R_z(yaw) R_y(pitch) R_x(roll)."""
        cr, sr = math.cos(self.roll), math.sin(self.roll)
        cp, sp = math.cos(self.pitch), math.sin(self.pitch)
        cy, sy = math.cos(self.yaw), math.sin(self.yaw)
        rx = np.array([[1.0, 0.0, 0.0], [0.0, cr, -sr], [0.0, sr, cr]])
        ry = np.array([[cp, 0.0, sp], [0.0, 1.0, 0.0], [-sp, 0.0, cp]])
        rz = np.array([[cy, -sy, 0.0], [sy, cy, 0.0], [0.0, 0.0, 1.0]])
        return rz @ ry @ rx

    def feet_at(self, feet: np.ndarray) -> np.ndarray:
        """Where feet standing at `feet` (n, 3) are in base_link once the torso took this
        pose: R^T (p - height e_z)."""
        return (np.asarray(feet, float) - np.array([0.0, 0.0, self.height])) @ self.rotation()


# the largest body pose offsets a command may ask (m, rad)
POSE_BOUNDS = dict(height=0.03, roll=0.25, pitch=0.25, yaw=0.25)


def roll_pitch(quat_wxyz: Sequence[float]) -> Tuple[float, float]:
    """Roll and pitch (rad, ZYX) of a unit quaternion (w, x, y, z), world <- body."""
    roll, pitch, _ = euler_zyx(quat_wxyz)
    return roll, pitch


def euler_zyx(quat_wxyz: Sequence[float]) -> Tuple[float, float, float]:
    """Roll, pitch and yaw (rad, ZYX) of a unit quaternion (w, x, y, z)."""
    roll, pitch, yaw = (float(a) for a in quat_to_rpy(quat_wxyz))
    return roll, pitch, yaw


def largest_triangle(xy: np.ndarray) -> float:
    """The area (m^2) of the largest triangle with corners among the points `xy` (n, 2)."""
    best = 0.0
    for i, j, k in combinations(range(len(xy)), 3):
        (x1, y1), (x2, y2) = xy[j] - xy[i], xy[k] - xy[i]
        best = max(best, 0.5 * abs(x1 * y2 - x2 * y1))
    return best


def walk_plane(feet: np.ndarray, min_area: float = 1e-3) -> Optional[Plane]:
    """(a, b, c) of the least-squares plane z = a x + b y + c through `feet` (n, 3); None with
    fewer than three points, or when no three of them span a triangle of `min_area` m^2 (the
    plane's tilt is then undetermined)."""
    pts = np.asarray(feet, float).reshape(-1, 3)
    if len(pts) < 3 or not np.isfinite(pts).all():
        return None
    if largest_triangle(pts[:, :2]) < min_area:
        return None
    design = np.column_stack([pts[:, 0], pts[:, 1], np.ones(len(pts))])
    (a, b, c), *_ = np.linalg.lstsq(design, pts[:, 2], rcond=None)
    return float(a), float(b), float(c)


def clearance(plane: Plane) -> float:
    """(P1): the body origin's distance above the plane, along its normal."""
    a, b, c = plane
    return -c / math.sqrt(1.0 + a * a + b * b)


def relative_tilt(plane: Plane) -> Tuple[float, float]:
    """(P1): the torso's roll and pitch relative to the plane (rad, ZYX)."""
    a, b, _ = plane
    return -math.atan(b), math.atan(a)


def plane_height(plane: Plane, x: float, y: float) -> float:
    a, b, c = plane
    return a * x + b * y + c


def _clamp(x: float, bound: float) -> float:
    return max(-bound, min(bound, x))


class PostureController:
    """(P1)-(P4), one tick at a time: the walk plane and the torso's twist."""

    def __init__(self, params: PostureParams, nominal_clearance: float) -> None:
        self.params = params.validate()
        if not (math.isfinite(nominal_clearance) and nominal_clearance > 0):
            raise ValueError('nominal_clearance must be > 0')
        self.nominal_clearance = nominal_clearance
        self.reference = BodyPose()                # the commanded pose offset
        self.rise = 0.0                            # m on h_ref: stride adaptation's (A4)
        self.yaw = 0.0                             # the torso's yaw over its footprint (rad)
        self.plane: Optional[Plane] = None
        self.clearance: Optional[float] = None     # the last estimate of (P1)
        self.twist = BodyTwist()

    def command(self, pose: BodyPose) -> None:
        """Take `pose` as the reference (ValueError with the reason when it is refused)."""
        problem = pose.problem()
        if problem:
            raise ValueError(problem)
        self.reference = pose

    def update(self, feet: np.ndarray, loads: Sequence[float],
               imu_quat: Optional[Sequence[float]], dt: float = 0.0,
               hold: bool = False) -> BodyTwist:
        """The torso's twist from this tick's feet (6, 3) in base_link, their normal loads (N)
        and the IMU's orientation (None: no levelling); dt s since the last tick. `hold`: a
        stance foot is beyond its leg's reach, the twist is zero this tick (the loops'
        anti-windup: a height error the legs cannot close does not drive the feet on)."""
        p, ref = self.params, self.reference
        standing = np.asarray(loads, float) > p.plane_load
        self.plane = walk_plane(np.asarray(feet, float)[standing], p.min_plane_area)
        self.clearance = None if self.plane is None else clearance(self.plane)
        vz = wx = wy = 0.0
        if self.clearance is not None:
            vz = _clamp(p.height_gain * (self.nominal_clearance + ref.height + self.rise
                                         - self.clearance), p.max_height_rate)
        if imu_quat is not None:
            roll, pitch = roll_pitch(imu_quat)
            ref_roll, ref_pitch = ref.roll, ref.pitch
            if self.plane is not None:
                rel_roll, rel_pitch = relative_tilt(self.plane)
                ground_roll, ground_pitch = roll - rel_roll, pitch - rel_pitch
                ref_roll = min(max(ref_roll, ground_roll - p.max_tilt),
                               ground_roll + p.max_tilt)
                ref_pitch = min(max(ref_pitch, ground_pitch - p.max_tilt),
                                ground_pitch + p.max_tilt)
            wx = _clamp(p.level_gain * (ref_roll - roll), p.max_tilt_rate)
            wy = _clamp(p.level_gain * (ref_pitch - pitch), p.max_tilt_rate)
        wz = _clamp(p.level_gain * (ref.yaw - self.yaw), p.max_tilt_rate)
        if hold:
            vz = wx = wy = wz = 0.0
        self.yaw += wz * max(dt, 0.0)
        self.twist = BodyTwist(vz, wx, wy, wz)
        return self.twist
