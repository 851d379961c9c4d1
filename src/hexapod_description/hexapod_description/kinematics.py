"""Leg kinematics of the paper (Sect. 2, eqs. 1-4) and forward kinematics; numpy, no ROS.

Frames: base_link (torso, REP-103). Each leg's TC frame sits at its mount on the hexagon,
x radially outward, z up (the transformation T_TC^Torso of eq. 2 is a translation to the
mount and a rotation by the mount angle about z). Joint angles follow the paper's Fig. 1(b):
theta1 (TC) about z, theta2 (CTr) the femur's elevation (+ lifts), theta3 (FTi) the tibia's
angle to the femur's line (0 straight, - bent down). All functions broadcast over leading
array dimensions: positions are (..., 3) arrays, angles (..., 3) arrays [tc, ctr, fti].
"""
from __future__ import annotations

from dataclasses import dataclass
import math
from typing import Dict

import numpy as np

from .robot import check_leg, JOINT_SUFFIXES, LEGS, RobotParams

# Relative margin kept inside the reach limits by the nearest-reachable projection, so that
# the arccos arguments stay strictly inside [-1, 1].
_REACH_MARGIN = 1e-9
_EDGE_TOLERANCE = 1e-9     # m
# How far beyond a leg's workspace sphere (l1 + l2 + l3 around its mount) a foot target is
# still taken (IK's nearest reachable point) rather than refused as absurd (the leg's input
# check, hexapod_leg_controller.leg.InputLimits)
TARGET_REACH_MARGIN = 0.1  # m


@dataclass(frozen=True)
class IKResult:
    """Joint angles (..., 3), always finite, and why a target could not be met exactly.

    out_of_reach: the target was farther than l2 + l3 or nearer than |l2 - l3| from the CTr
    joint; the angles place the foot at the nearest point of the reachable shell on the ray
    from the CTr joint through the target. beyond_limits: the exact solution exceeded a joint
    limit; those angles were clamped to the limit. reachable = neither.
    """

    angles: np.ndarray
    out_of_reach: np.ndarray
    beyond_limits: np.ndarray

    @property
    def reachable(self) -> np.ndarray:
        return ~(self.out_of_reach | self.beyond_limits)

    def reason(self) -> str:
        """A human-readable summary ('' when every target was reachable)."""
        parts = []
        if np.any(self.out_of_reach):
            parts.append(f'{int(np.sum(self.out_of_reach))} target(s) outside the leg reach')
        if np.any(self.beyond_limits):
            parts.append(f'{int(np.sum(self.beyond_limits))} target(s) beyond joint limits')
        return '; '.join(parts)


def _rot_z(a: np.ndarray) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    z, o = np.zeros_like(a), np.ones_like(a)
    return np.stack([np.stack([c, -s, z], -1), np.stack([s, c, z], -1),
                     np.stack([z, z, o], -1)], -2)


def _rot_y(a: np.ndarray) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    z, o = np.zeros_like(a), np.ones_like(a)
    return np.stack([np.stack([c, z, s], -1), np.stack([z, o, z], -1),
                     np.stack([-s, z, c], -1)], -2)


# the foot frame's fixed turn from the tibia's (foot_rotation's last factor)
_FOOT_TURN = _rot_y(np.full((), -np.pi / 2))


class LegKinematics:
    """IK (eqs. 1-4) and FK of one leg, in base_link."""

    def __init__(self, robot: RobotParams, leg: str) -> None:
        self.leg = check_leg(leg)
        self.l1, self.l2, self.l3 = robot.coxa.length, robot.femur.length, robot.tibia.length
        self.mount = robot.mount_position(leg)
        self.mount_angle = robot.mount_angles[leg]
        c, s = math.cos(self.mount_angle), math.sin(self.mount_angle)
        self._r = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
        self.mount_rotation = self._r       # base_link <- the TC frame (eq. 2's rotation)
        self.lower = np.array([robot.limits[j].lower for j in JOINT_SUFFIXES])
        self.upper = np.array([robot.limits[j].upper for j in JOINT_SUFFIXES])
        self.r_max = self.l2 + self.l3
        self.target_radius = self.l1 + self.r_max + TARGET_REACH_MARGIN    # (m, from mount)
        self.r_min = abs(self.l2 - self.l3)
        # _ik_one's constants: the same operations as the batch path's, done once
        self._r_lo, self._r_hi = self.r_min * (1 + _REACH_MARGIN), self.r_max * (1 - _REACH_MARGIN)
        self._c2, self._l2x2 = -self.l3 ** 2 + self.l2 ** 2, 2 * self.l2
        self._l2sq, self._l3sq, self._l2l3x2 = self.l2 ** 2, self.l3 ** 2, 2 * self.l2 * self.l3
        self._lower, self._upper = self.lower.tolist(), self.upper.tolist()

    def to_tc(self, p_base: np.ndarray) -> np.ndarray:
        """Eq. (2): p^TC = (T_TC^Torso)^-1 p^Torso."""
        return (np.asarray(p_base, dtype=float) - self.mount) @ self._r

    def from_tc(self, p_tc: np.ndarray) -> np.ndarray:
        return np.asarray(p_tc, dtype=float) @ self._r.T + self.mount

    def ik(self, p_base: np.ndarray) -> IKResult:
        """Joint angles placing the foot tip at p_base (..., 3); eqs. (1)-(4).

        Raises ValueError for non-finite input. Eq. (3) is evaluated as
        acos(.) + atan2(p_z - CTr_z, d), d the horizontal CTr-foot distance, which equals the
        paper's acos(.) - asin((CTr_z - p_z) / r) for d > 0 and stays right for d <= 0.
        """
        p = np.asarray(p_base, dtype=float)
        if p.shape[-1:] != (3,):
            raise ValueError(f'foot position must have shape (..., 3), got {p.shape}')
        if not (all(map(math.isfinite, p.tolist())) if p.ndim == 1 else np.all(np.isfinite(p))):
            raise ValueError('foot position is not finite (NaN or inf)')
        if p.ndim == 1:
            return self._ik_one(p)
        q = self.to_tc(p)
        theta1 = np.arctan2(q[..., 1], q[..., 0])                         # eq. (1)
        d = np.hypot(q[..., 0], q[..., 1]) - self.l1
        dz = q[..., 2]                                                    # CTr_z = 0 in TC
        r = np.hypot(d, dz)
        # a target on the edge is within reach: r computed from it may round 1e-17 past it
        out = (r > self.r_max + _EDGE_TOLERANCE) | (r < self.r_min - _EDGE_TOLERANCE)
        r_c = np.clip(r, self.r_min * (1 + _REACH_MARGIN), self.r_max * (1 - _REACH_MARGIN))
        l2, l3 = self.l2, self.l3
        theta2 = (np.arccos(np.clip((-l3 ** 2 + l2 ** 2 + r_c ** 2) / (2 * l2 * r_c), -1, 1))
                  + np.arctan2(dz, d))                                    # eq. (3)
        theta3 = -np.pi + np.arccos(
            np.clip((-r_c ** 2 + l2 ** 2 + l3 ** 2) / (2 * l2 * l3), -1, 1))  # eq. (4)
        angles = np.stack([theta1, theta2, theta3], axis=-1)
        clamped = np.clip(angles, self.lower, self.upper)
        beyond = np.any(clamped != angles, axis=-1)
        return IKResult(clamped, np.asarray(out), np.asarray(beyond))

    def _ik_one(self, p: np.ndarray) -> IKResult:
        """ik of one foot position (3,): the same IEEE operations in the same order (the same
        bits), without the array machinery of the batch path (a leg's tick calls this). The
        numbers are plain floats where the operation is the same one: + - * /, min/max for
        clip, and libm's atan2 and acos, which numpy's arctan2 and arccos of one float64 call
        too; hypot stays numpy's (libm's hypot: Python's math.hypot rounds differently), the
        matrix product stays numpy's (BLAS). test_kinematics_bits.py holds this to the batch
        formulas, bit for bit."""
        q = self.to_tc(p).tolist()
        theta1 = math.atan2(q[1], q[0])                                   # eq. (1)
        d = float(np.hypot(q[0], q[1])) - self.l1
        dz = q[2]                                                         # CTr_z = 0 in TC
        r = float(np.hypot(d, dz))
        out = r > self.r_max + _EDGE_TOLERANCE or r < self.r_min - _EDGE_TOLERANCE
        r_c = min(max(r, self._r_lo), self._r_hi)
        theta2 = (math.acos(min(max((self._c2 + r_c ** 2) / (self._l2x2 * r_c), -1), 1))
                  + math.atan2(dz, d))                                    # eq. (3)
        theta3 = -math.pi + math.acos(
            min(max((-r_c ** 2 + self._l2sq + self._l3sq) / self._l2l3x2, -1), 1))  # (4)
        angles = (theta1, theta2, theta3)
        clamped = [min(max(a, lo), hi) for a, lo, hi in zip(angles, self._lower, self._upper)]
        beyond = clamped[0] != theta1 or clamped[1] != theta2 or clamped[2] != theta3
        return IKResult(np.array(clamped), np.asarray(out), np.asarray(beyond))

    def fk(self, angles: np.ndarray) -> np.ndarray:
        """Foot-tip position in base_link for joint angles (..., 3)."""
        a = np.asarray(angles, dtype=float)
        if a.ndim == 1:
            return self._fk_one(a)
        t1, t2, t3 = a[..., 0], a[..., 1], a[..., 2]
        rho = self.l1 + self.l2 * np.cos(t2) + self.l3 * np.cos(t2 + t3)
        z = self.l2 * np.sin(t2) + self.l3 * np.sin(t2 + t3)
        return self.from_tc(np.stack([rho * np.cos(t1), rho * np.sin(t1), z], axis=-1))

    def _fk_one(self, a: np.ndarray) -> np.ndarray:
        """fk of one leg's angles (3,): the batch formulas on plain floats (libm's cos and sin,
        as numpy's of one float64), the matrix product numpy's; the same bits."""
        t1, t2, t3 = a.tolist()
        rho = self.l1 + self.l2 * math.cos(t2) + self.l3 * math.cos(t2 + t3)
        z = self.l2 * math.sin(t2) + self.l3 * math.sin(t2 + t3)
        return np.array([rho * math.cos(t1), rho * math.sin(t1), z]) @ self._r.T + self.mount

    def foot_rotation(self, angles: np.ndarray) -> np.ndarray:
        """Rotation base_link <- {leg}_foot (..., 3, 3); the foot frame's z axis points along
        the tibia from the tip to the FTi joint (see robot.yaml, foot)."""
        a = np.asarray(angles, dtype=float)
        if a.ndim == 1:             # one leg's angles: the same matrices, built from floats
            t, b = self.mount_angle + float(a[0]), -(float(a[1]) + float(a[2]))
            c, s, cb, sb = math.cos(t), math.sin(t), math.cos(b), math.sin(b)
            return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]) @ np.array(
                [[cb, 0.0, sb], [0.0, 1.0, 0.0], [-sb, 0.0, cb]]) @ _FOOT_TURN
        r_tibia = _rot_z(self.mount_angle + a[..., 0]) @ _rot_y(-(a[..., 1] + a[..., 2]))
        return r_tibia @ _rot_y(np.full(a.shape[:-1], -np.pi / 2))


def hexapod_kinematics(robot: RobotParams) -> Dict[str, LegKinematics]:
    """LegKinematics for every leg."""
    return {leg: LegKinematics(robot, leg) for leg in LEGS}
