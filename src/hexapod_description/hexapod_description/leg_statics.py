"""A leg's statics and the foot force its servos' torques imply; numpy, no ROS.

Where a robot has no foot load cells (a PhantomX, most X-series builds), every servo still
reports its torque (an AX/MX's present load, an X-series' present current times its torque
constant), and a leg's three joint torques are its foot force through the leg's Jacobian.
The joint-space balance of one leg (its base held by the torso), with the servo's own
dynamics and the links' inertia on the left:

    (M(q) + A) q'' + b q' + f_c sgn(q') = tau + tau_g(q) + J(q)^T F       (S1)

tau the servo torques (as reported), tau_g = sum_k m_k J_k(q)^T g the generalized force of
gravity on the leg's links (each a uniform rod, its mass at its middle: mjcf.segment_inertial),
g in base_link (the IMU's orientation, or upright), J = dp/dq the foot tip's Jacobian in
base_link (the derivative of the forward kinematics of eqs. 1-4, `foot_jacobian`), F the force
of the ground on the foot, M(q) the links' inertia (`mass_matrix`), A, b and f_c the servo's
armature (reflected rotor inertia), damping and gears' dry friction (its sign smoothed over
FRICTION_SPEED; at rest the friction is anywhere in [-f_c, f_c], which no estimate can tell).
Left out: the Coriolis terms and the torso's own motion (the leg's base accelerates). So

    F = J^-T ((M + A) q'' + b q' + f_c sgn(q') - tau - tau_g)          (S2)

solved as damped least squares, F = J (J^T J + lambda^2 I)^-1 r, which is J^-T r where J is
well conditioned and stays bounded at the stretched leg (theta3 = 0) and over the TC axis.
Why the servo's dynamics are in: a swinging leg's servo torque is mostly its rotor's inertia
and damping (the XM430's 0.045 kg m^2 at 8 rad/s^2 is 0.36 N m, its 1.08 N m s/rad at 2 rad/s
is 2 N m: 4 to 20 N at a foot 0.1 m away), which a static estimate reads as a touchdown.
Over a control period T from tick k-1 to tick k, the mean of (S1) is (M, J and tau_g held at
their values at tick k: exact for the armature and damping terms)

    (M + A) (q'_k - q'_k-1) / T + b (q_k - q_k-1) / T
        = mean(tau + tau_g + J^T F - f_c sgn(q'))                                    (S3)

so the estimate uses the differences of the reported angles and speeds (what a driver has at
any rate) with the period's mean torque: a servo that reports a filtered load or current
(realism effort_filter mean). With a point sample of the torque (effort_filter sample) the
servo's transients inside the period (it chases a stepped target) are aliased into F.

The load cell reads the foot's load on the leg, which is F itself (the foot's mass
neglected), in {leg}_foot (kinematics.foot_rotation): F_foot = R_foot^T F, whose z is the
leg controller's normal load. The estimate is published where the load cells' would be
(/feet/<leg>/wrench, torque zero) and announced as `foot_force: estimated`
(hexapod_dynamixel.capabilities).
"""
from __future__ import annotations

from dataclasses import dataclass
import math
from typing import Dict, Optional, Sequence, Tuple

import numpy as np

from .kinematics import hexapod_kinematics, LegKinematics
from .mjcf import segment_inertial
from .robot import LEGS, RobotParams, Servo

DAMPING_LAMBDA = 1e-3      # m: the damped least squares' lambda (a tenth of the foot's size)
FRICTION_SPEED = 0.05     # rad/s: the friction's sign smoothed over this speed (tanh)
UPRIGHT = (1.0, 0.0, 0.0, 0.0)     # w x y z: the orientation assumed without an IMU


def foot_jacobian(kin: LegKinematics, angles: Sequence[float]) -> np.ndarray:
    """J = dp/dq (3, 3) of the foot tip in base_link at joint angles [tc, ctr, fti]: the
    derivative of kinematics.fk's chain (eqs. 1-4), column i the foot's velocity per unit
    speed of joint i."""
    t1, t2, t3 = (float(a) for a in angles)
    c1, s1 = math.cos(t1), math.sin(t1)
    c2, s2, c23, s23 = math.cos(t2), math.sin(t2), math.cos(t2 + t3), math.sin(t2 + t3)
    rho = kin.l1 + kin.l2 * c2 + kin.l3 * c23              # radial reach in the TC frame
    drho2, dz2 = -kin.l2 * s2 - kin.l3 * s23, kin.l2 * c2 + kin.l3 * c23
    drho3, dz3 = -kin.l3 * s23, kin.l3 * c23
    j_tc = np.array([[-rho * s1, drho2 * c1, drho3 * c1],
                     [rho * c1, drho2 * s1, drho3 * s1],
                     [0.0, dz2, dz3]])
    return kin.mount_rotation @ j_tc                                   # TC frame -> base_link


def link_jacobians(robot: RobotParams, kin: LegKinematics, angles: Sequence[float]
                   ) -> Tuple[Tuple[float, np.ndarray, float, np.ndarray], ...]:
    """Per link (coxa, femur, tibia): its mass, the Jacobian (3, 3) of its centre of mass (its
    middle: mjcf.segment_inertial) in the TC frame, its inertia about a transverse axis, and
    its elevation (rad: 0 for the coxa, theta2, theta2 + theta3)."""
    t1, t2, t3 = (float(a) for a in angles)
    l1, l2, l3 = kin.l1, kin.l2, kin.l3
    c1, s1 = math.cos(t1), math.sin(t1)
    c2, s2, c23, s23 = math.cos(t2), math.sin(t2), math.cos(t2 + t3), math.sin(t2 + t3)
    # (link, reach of its middle, d reach/d q2, d reach/d q3, dz/dq2, dz/dq3, elevation)
    rows = ((robot.coxa, l1 / 2, 0.0, 0.0, 0.0, 0.0, 0.0),
            (robot.femur, l1 + l2 / 2 * c2, -l2 / 2 * s2, 0.0, l2 / 2 * c2, 0.0, t2),
            (robot.tibia, l1 + l2 * c2 + l3 / 2 * c23, -l2 * s2 - l3 / 2 * s23,
             -l3 / 2 * s23, l2 * c2 + l3 / 2 * c23, l3 / 2 * c23, t2 + t3))
    out = []
    for seg, rho, dr2, dr3, dz2, dz3, elevation in rows:
        j = np.array([[-rho * s1, dr2 * c1, dr3 * c1],
                      [rho * c1, dr2 * s1, dr3 * s1],
                      [0.0, dz2, dz3]])
        out.append((seg.mass, j, segment_inertial(seg).diag[1], elevation))
    return tuple(out)


def gravity_torques(robot: RobotParams, kin: LegKinematics, angles: Sequence[float],
                    gravity_base: np.ndarray) -> np.ndarray:
    """tau_g (3,): the generalized force of gravity on the leg's links, sum_k m_k J_k^T g,
    g (3,) in base_link."""
    g_tc = kin.mount_rotation.T @ np.asarray(gravity_base, float)      # base_link -> TC frame
    return sum(m * (j.T @ g_tc) for m, j, _, _ in link_jacobians(robot, kin, angles))


def mass_matrix(robot: RobotParams, kin: LegKinematics, angles: Sequence[float]) -> np.ndarray:
    """M(q) (3, 3) of the leg's links, its base held: sum_k m_k J_k^T J_k and each rod's
    rotation (about z with theta1', about the CTr/FTi axis with the elevations' rates)."""
    m_q = np.zeros((3, 3))
    for k, (m, j, transverse, elevation) in enumerate(link_jacobians(robot, kin, angles)):
        m_q += m * (j.T @ j)
        axial = segment_inertial((robot.coxa, robot.femur, robot.tibia)[k]).diag[0]
        m_q[0, 0] += transverse * math.cos(elevation) ** 2 + axial * math.sin(elevation) ** 2
        pitch = np.array([0.0, 1.0 if k >= 1 else 0.0, 1.0 if k == 2 else 0.0])
        m_q += transverse * np.outer(pitch, pitch)
    return m_q


def gravity_in_base(imu_quat: Sequence[float], gravity: float) -> np.ndarray:
    """g (3,) in base_link from the torso's orientation w x y z (world <- base_link) and the
    signed gravity (robot.yaml simulation.gravity, -9.81)."""
    w, x, y, z = (float(v) for v in imu_quat)
    n = math.sqrt(w * w + x * x + y * y + z * z)
    if not (math.isfinite(n) and n > 0.5):
        raise ValueError(f'orientation is not a unit quaternion: {tuple(imu_quat)}')
    w, x, y, z = w / n, x / n, y / n, z / n
    # the world's z axis in base_link: the third row of R(world <- base)
    return gravity * np.array([2 * (x * z - w * y), 2 * (y * z + w * x),
                               1 - 2 * (x * x + y * y)])


def foot_force(kin: LegKinematics, angles: Sequence[float], residual: np.ndarray
               ) -> np.ndarray:
    """F (3,) in base_link with J^T F = residual (eq. S2's right side), damped least squares."""
    j = foot_jacobian(kin, angles)
    lam2 = DAMPING_LAMBDA ** 2
    return j @ np.linalg.solve(j.T @ j + lam2 * np.eye(3), np.asarray(residual, float))


@dataclass(frozen=True)
class ServoDynamics:
    """The servo's terms of eq. S1: armature A (kg m^2), damping b (N m s/rad) and its gears'
    Coulomb friction f_c (N m)."""

    armature: float
    damping: float
    frictionloss: float

    @classmethod
    def of(cls, servo: Servo) -> 'ServoDynamics':
        return cls(servo.armature, servo.damping, servo.frictionloss)


class FootForceEstimator:
    """Every foot's force from the 18 joints' angles, speeds and torques of each tick (eq. S2),
    in {leg}_foot as a load cell reads it. One per run: it keeps the last tick's speeds for
    q'' (the first tick: q'' = 0)."""

    def __init__(self, robot: RobotParams, servo: Servo,
                 legs: Sequence[str] = LEGS) -> None:
        self.robot, self.legs = robot, tuple(legs)
        self.kin: Dict[str, LegKinematics] = hexapod_kinematics(robot)
        self.servo = ServoDynamics.of(servo)
        self.gravity = float(robot.sim.get('gravity', -9.81))
        self._last: Optional[Tuple[np.ndarray, np.ndarray]] = None   # q, q'
        self._last_t = 0.0

    def update(self, t: float, position: Sequence[float], velocity: Sequence[float],
               effort: Sequence[float], imu_quat: Sequence[float] = UPRIGHT) -> np.ndarray:
        """(legs, 3) foot forces (N, {leg}_foot) at time t (s) from 3 x legs joints' angles
        (rad), speeds (rad/s) and torques (N m), leg by leg in the order [tc, ctr, fti]."""
        q, dq, tau = (np.asarray(a, float).reshape(len(self.legs), 3)
                      for a in (position, velocity, effort))
        if not (np.all(np.isfinite(q)) and np.all(np.isfinite(dq)) and
                np.all(np.isfinite(tau))):
            raise ValueError('joint angles, speeds and torques must be finite')
        dt = t - self._last_t
        if self._last is not None and dt > 0:   # the period's mean q'' and q' (S3)
            ddq, mean_dq = (dq - self._last[1]) / dt, (q - self._last[0]) / dt
        else:
            ddq, mean_dq = np.zeros_like(dq), dq
        self._last, self._last_t = (q.copy(), dq.copy()), t
        g = gravity_in_base(imu_quat, self.gravity)
        s = self.servo
        out = np.zeros((len(self.legs), 3))
        for i, leg in enumerate(self.legs):
            kin = self.kin[leg]
            inertia = mass_matrix(self.robot, kin, q[i]) + s.armature * np.eye(3)
            residual = (inertia @ ddq[i] + s.damping * mean_dq[i]
                        + s.frictionloss * np.tanh(mean_dq[i] / FRICTION_SPEED) - tau[i]
                        - gravity_torques(self.robot, kin, q[i], g))
            f_base = foot_force(kin, q[i], residual)
            out[i] = kin.foot_rotation(q[i]).T @ f_base
        return out
