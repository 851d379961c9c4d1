"""Leg-inertial odometry: the torso's pose in REP-105's `odom` frame from what a robot senses,
the 18 joint positions, the six feet's loads and the IMU; no ROS.

Frames: `base_link` the torso; `odom` fixed to the ground where the run began, z up against
gravity, with base_link's x, y and yaw zero at the first tick and its z the torso's height
above the feet it stood on. Tick k, period T:

Contact. A foot is loaded when its normal load (the sensor's z, along the tibia, as the legs
read it) is above force_threshold, by the legs' own state machine with their hysteresis
(hexapod_leg_controller.contact). A foot loaded at k-1 and at k is a stance foot, assumed
fixed to the ground; one whose distance to the others' ground changed by more than
slip_tolerance between the two ticks slipped and is left out (slip_rejected counts it).

Feet. p_i = FK_i(q_i) in base_link (eqs. 1-4 forward, kinematics.LegKinematics.fk), the centre
of the foot's sphere (radius r); c_i(k) the stance feet centred on their centroid c(k). A stance
foot rolls: its centre moves by dPhi_i x r e_z, dPhi_i = Log(R_k F_i(k) (R_{k-1} F_i(k-1))^T) the
tibia's turn in odom (F_i the foot's frame in base_link, kinematics.foot_rotation), as a sphere
rolling without slip on level ground does (over a 15 mm step of the torso, about 1 mm).

Attitude R (odom <- base_link), a complementary filter on SO(3) (Mahony et al. 2008, "Nonlinear
complementary filters on the special orthogonal group") with the legs as a second rate sensor:

    w_g = w_imu - b                                    the gyro, bias-corrected        (O1)
    w_l = Log(dR_l) / T,  dR_l = argmin_R sum_i |R c_i(k) - c_i(k-1)|^2                (O2)
          Kabsch's rotation over >= 3 stance feet that span a plane; the feet are fixed,
          so R_k = R_{k-1} dR_l: the legs measure the torso's turn between the ticks
    e_a = (a / |a|) x (R^T e_z)   the tilt error, when | |a| - g | < accel_gate        (O3)
    w = w_g + k_l (w_l - w_g) + k_a e_a                                                (O4)
    b <- b - k_b (w_l - w_g) T     the legs observe every axis of the gyro's bias      (O5)
    k = max(P / (P + s_l^2), k_b T),  b <- b - k (w_l - w_g),  P <- (1 - k) P          (O5b)
          with bias_prior s_b > 0: P starts at s_b^2 (a Kalman gain for a constant bias
          measured with noise s_l, the leg_rate_noise): the first tick's gain is
          s_b^2 / (s_b^2 + s_l^2) (0.96 with 0.01 and 0.002), then about 1 / n, the mean of
          the n differences so far, down to O5's k_b T after about 1 / (k_b T) ticks (67 at
          20 Hz); O5 alone forgets its zero start over 1 / k_b s (an unknown 0.005 rad/s
          bias cost 0.3 deg of yaw in O5's first 3 s)

The legs miss the turns of a stance that slides (the tripods' hand-over: in the simulator the
legs saw -0.1 deg of a 1.7 deg turn over 30 s that the gyro saw to 0.01 deg), so while walking
k_l and k_b are small, and the gyro is trusted over a tick; a difference above bias_gate
is a slide (a turn in place pivots the feet: the legs saw 9 % of a 27 deg/s turn), learnt
from not at all, and the bias stays within bias_gate; standing still (six feet down and
none moving) the legs are right, k_l = 1 and k_b = still_bias_gain learns the bias fast.
    R_k = R_{k-1} Exp(w T)                                                             (O6)

`attitude` chooses what references the tilt: `tilt` (the default) takes roll and pitch from the
IMU's own orientation where it gives one (its fusion is referenced to gravity at its own rate;
the yaw it integrates drifts, or follows a magnetometer near steel motors) and keeps (O1, O2,
O4-O6) for the yaw; without an orientation in the IMU's message it is `filter`, all of (O1-O6).
`imu` takes the IMU's whole orientation, its yaw from the first tick's. Why not the
accelerometer where there is an orientation: at 20 Hz a sample of a torso whose servos chase
targets stepped every tick is biased (0.6 m/s^2 forward on flat ground in the simulator, 3.6 deg
of pitch; the period's mean is 0): docs/odometry.md.

Translation, a linear Kalman filter (kalman.py: filterpy's, bit for bit) on x = [p, v] in odom:

    predict  p += v T + a_w T^2 / 2,  v += a_w T,   a_w = R a - g e_z                  (O7)
             Q = sigma_a^2 G G^T,  G = [T^2/2 I; T I]   (white acceleration noise)
    update   z = (R_{k-1} c(k-1) - R_k c(k) + r sum_i w_i dPhi_i x e_z) / T: the stance  (O8)
             feet's (weighted) centroid, rolling on the ground, its position p + R c in odom;
             H = [0 I], R_z = sigma_v^2 sum_i w_i^2 I (sum_i w_i = 1; 1/n for n equal
             feet); an update whose innovation's Mahalanobis distance squared is above
             innovation_gate (chi^2, 3 dof) is refused (a slip of the whole stance)

Without accel_prediction (the default) a_w = 0 in (O7): a constant-velocity model whose
sigma_a covers the torso's accelerations. A 20 Hz sample of the accelerometer is not the
tick's mean: the impact of a foot integrated over a whole period put 0.5 m/s into the
velocity in the simulator (docs/odometry.md).

The published covariance is the filter's for position and velocity; roll and pitch have the
accelerometer's tilt_std, yaw a random walk of yaw_drift (rad / sqrt(s)) from zero at the start,
the angular rate gyro_std.
"""
from __future__ import annotations

from dataclasses import dataclass
import math
from typing import Any, List, Mapping, Optional, Sequence, Tuple

from hexapod_description.kinematics import hexapod_kinematics
from hexapod_description.parameters import defaults
from hexapod_description.robot import LEGS, RobotParams, STANCE
from hexapod_leg_controller.contact import ContactParams, ContactStateMachine
import numpy as np

from .kalman import KalmanFilter
from .parameters import ESTIMATOR_PARAMETERS

G = 9.81                    # m/s^2, the standard gravity the accelerometer reads at rest
# |joint| (rad), |w| (rad/s), |a| (m/s^2), |F| (N) above which an input is not a robot's
INPUT_LIMITS = dict(joint=2 * math.pi, gyro=100.0, accel=1000.0, force=10000.0)


@dataclass
class ImuReading:
    gyro: np.ndarray                    # (3,) rad/s, base_link
    accel: np.ndarray                   # (3,) m/s^2, base_link, specific force (+g up at rest)
    quat: Optional[np.ndarray] = None   # (4,) w x y z, when the IMU gives one


@dataclass
class Estimate:
    """One tick's odometry: base_link in odom."""

    stamp_ns: int
    position: np.ndarray            # (3,) m, odom
    quat: np.ndarray                # (4,) w x y z, odom <- base_link
    velocity: np.ndarray            # (3,) m/s, base_link (nav_msgs/Odometry's twist frame)
    angular_velocity: np.ndarray    # (3,) rad/s, base_link
    pose_covariance: np.ndarray     # (6, 6) x y z, rotation about x y z (odom)
    twist_covariance: np.ndarray    # (6, 6) base_link
    stance: Tuple[str, ...]         # the feet that gave this tick's leg odometry
    loaded: Tuple[bool, ...]        # every foot's contact, LEGS order


@dataclass
class Counts:
    ticks: int = 0
    refused: int = 0                # inputs refused (not finite, absurd, wrong length)
    slip_rejected: int = 0          # stance feet left out as slipping
    updates: int = 0                # Kalman updates from the legs
    gated: int = 0                  # updates refused by the innovation gate
    leg_rates: int = 0              # ticks whose legs measured the angular rate (O2)


def skew(v: np.ndarray) -> np.ndarray:
    return np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])


_H = np.hstack([np.zeros((3, 3)), np.eye(3)])     # O8: the velocity of x = [p, v]
_EYE = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))


def so3_exp(w: np.ndarray) -> np.ndarray:
    """Exp: a rotation vector (rad) to its rotation matrix (Rodrigues):
    I + sin(a) / a K + (1 - cos(a)) / a^2 K K, K = skew(w), a = |w|. (The sums element by
    element in plain floats, the same operations as numpy's; the product numpy's.)"""
    angle = float(np.linalg.norm(w))
    k = skew(w)
    if angle < 1e-9:
        return np.eye(3) + k
    s = math.sin(angle) / angle
    kk = ((1.0 - math.cos(angle)) / angle ** 2 * k @ k).tolist()
    return np.array([[e + s * x + y for e, x, y in zip(er, kr, yr)]
                     for er, kr, yr in zip(_EYE, k.tolist(), kk)])


def so3_log(r: np.ndarray) -> np.ndarray:
    """Log: a rotation matrix to its rotation vector (rad), angles below pi. (Plain floats:
    numpy's trace of a 3 x 3 is the sum from the first diagonal element on, as here.)"""
    (r00, r01, r02), (r10, r11, r12), (r20, r21, r22) = r.tolist()
    c = min(1.0, max(-1.0, (r00 + r11 + r22 - 1.0) / 2.0))
    angle = math.acos(c)
    v = (r21 - r12, r02 - r20, r10 - r01)
    if angle < 1e-9:
        return np.array([x / 2.0 for x in v])
    f = angle / (2.0 * math.sin(angle))
    return np.array([x * f for x in v])


def cross(a: Sequence[float], b: Sequence[float]) -> np.ndarray:
    """a x b of two 3-vectors: np.cross's products and differences, in plain floats."""
    a0, a1, a2 = (float(x) for x in a)
    b0, b1, b2 = (float(x) for x in b)
    return np.array([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0])


def quat_matrix(q: Sequence[float]) -> np.ndarray:
    """(w, x, y, z) -> rotation matrix."""
    w, x, y, z = (np.asarray(q, float) / np.linalg.norm(q)).tolist()
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def matrix_quat(r: np.ndarray) -> np.ndarray:
    """Rotation matrix -> (w, x, y, z), w >= 0 (Shepperd's method, stable for any angle)."""
    t = np.trace(r)
    if t > 0:
        s = 2.0 * math.sqrt(t + 1.0)
        q = [s / 4, (r[2, 1] - r[1, 2]) / s, (r[0, 2] - r[2, 0]) / s, (r[1, 0] - r[0, 1]) / s]
    else:
        i = int(np.argmax(np.diag(r)))
        j, k = (i + 1) % 3, (i + 2) % 3
        s = 2.0 * math.sqrt(1.0 + r[i, i] - r[j, j] - r[k, k])
        q = [0.0] * 4
        q[0] = (r[k, j] - r[j, k]) / s
        q[1 + i], q[1 + j], q[1 + k] = s / 4, (r[j, i] + r[i, j]) / s, (r[k, i] + r[i, k]) / s
    q = np.array(q)
    return q if q[0] >= 0 else -q


def yaw_of(r: np.ndarray) -> float:
    """The yaw of R = Rz(yaw) Ry(pitch) Rx(roll)."""
    return math.atan2(r[1, 0], r[0, 0])


def rot_z(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def _far_from_median(d: List[List[float]], tolerance: float) -> List[bool]:
    """Which rows of d (n, 3) are farther than tolerance from the rows' median (per column,
    the mean of the middle two for an even n): np.linalg.norm(d - np.median(d, axis=0),
    axis=1) > tolerance, the same operations in plain floats (the norm's sum of squares
    from the first on)."""
    n = len(d)
    mid = [c[n // 2] if n % 2 else (c[n // 2 - 1] + c[n // 2]) / 2.0
           for c in map(sorted, zip(*d))]
    return [math.sqrt((x - mid[0]) * (x - mid[0]) + (y - mid[1]) * (y - mid[1])
                      + (z - mid[2]) * (z - mid[2])) > tolerance for x, y, z in d]


def kabsch(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """The rotation R minimising sum |R a_i - b_i|^2 over centred point sets (n, 3)."""
    u, _, vt = np.linalg.svd(a.T @ b)
    d = 1.0 if np.linalg.det(vt.T @ u.T) > 0 else -1.0
    return vt.T @ np.diag([1.0, 1.0, d]) @ u.T


def tilt_from_accel(accel: np.ndarray) -> np.ndarray:
    """R (yaw 0) whose z axis in base_link is along the specific force a (at rest: up)."""
    up = accel / np.linalg.norm(accel)
    roll = math.atan2(up[1], up[2])
    pitch = math.atan2(-up[0], math.hypot(up[1], up[2]))
    cr, sr, cp, sp = math.cos(roll), math.sin(roll), math.cos(pitch), math.sin(pitch)
    return np.array([[cp, sp * sr, sp * cr], [0.0, cr, -sr], [-sp, cp * sr, cp * cr]])


class StateEstimator:
    """The estimator's state and its tick (see the module)."""

    def __init__(self, robot: RobotParams, values: Mapping[str, Any]) -> None:
        """With parameter values (ESTIMATOR_PARAMETERS, missing ones at their defaults, others
        ignored; the period is the stamps'); ValueError naming the parameter when refused."""
        known = defaults(ESTIMATOR_PARAMETERS)
        for p in ESTIMATOR_PARAMETERS:
            if p.name in values:
                known[p.name] = p.check(values[p.name])
        self.values = known
        contact = ContactParams(force_threshold=known['force_threshold'],
                                hysteresis=known['hysteresis']).validate()
        self.contact = [ContactStateMachine(contact) for _ in LEGS]
        self.kin = [k for _, k in sorted(hexapod_kinematics(robot).items(),
                                         key=lambda kv: LEGS.index(kv[0]))]
        self.counts = Counts()
        self.kf = KalmanFilter(6)
        self._start = None                              # the first tick's stamp (ns)
        self.rotation = np.eye(3)                       # odom <- base_link
        self.bias = np.zeros(3)                         # the gyro's (rad/s)
        self._bias_var = self._bias_prior()             # P of O5b (None: O5 alone)
        self._yaw0: Optional[np.ndarray] = None         # attitude imu: the start's yaw
        self._feet: Optional[np.ndarray] = None         # last tick's feet (6, 3), base_link
        self._loaded = [False] * len(LEGS)
        self._loads = np.zeros(len(LEGS))
        self._frames: Optional[np.ndarray] = None       # last tick's feet frames (6, 3, 3)
        self.foot_radius = robot.foot_radius
        self._last_ns: Optional[int] = None
        self._model_of: Optional[tuple] = None          # ((T, accel_std), F, B, Q) of O7

    # ----------------------------------------------------------------------- inputs
    def problem(self, joints: Sequence[float], loads: Sequence[float], imu: ImuReading) -> str:
        """Why a tick's inputs are refused ('' : taken): lengths, finiteness, magnitudes.
        (Plain floats for the checks of every tick: the same decisions as numpy's.)"""
        for name, value, n, limit in (('joint positions', joints, 3 * len(LEGS), 'joint'),
                                      ('foot loads', loads, len(LEGS), 'force'),
                                      ('gyro', imu.gyro, 3, 'gyro'),
                                      ('accelerometer', imu.accel, 3, 'accel')):
            a = np.asarray(value, dtype=float)
            if a.shape != (n,):
                return f'{name}: {a.size} values, expected {n}'
            x = a.tolist()
            if not all(map(math.isfinite, x)):
                return f'{name}: not finite'
            if max(map(abs, x)) > INPUT_LIMITS[limit]:
                return f'{name}: beyond {INPUT_LIMITS[limit]:g}'
        if imu.quat is not None:
            q = np.asarray(imu.quat, dtype=float)
            if q.shape != (4,) or not all(map(math.isfinite, q.tolist())) or \
                    abs(np.linalg.norm(q) - 1) > 1e-3:
                return 'IMU orientation: not a unit quaternion'
        elif self.values['attitude'] == 'imu':
            return 'IMU orientation: none, and attitude is imu (tilt or filter do without)'
        return ''

    # ------------------------------------------------------------------------- tick
    def tick(self, stamp_ns: int, joints: Sequence[float], loads: Sequence[float],
             imu: ImuReading) -> Estimate:
        """Tick at stamp_ns (ns) on its inputs (joints in LEGS order, each leg's tc ctr fti;
        loads the feet's normal loads, LEGS order); ValueError when they are refused
        (problem), nothing changed then."""
        why = self.problem(joints, loads, imu)
        if why:
            self.counts.refused += 1
            raise ValueError(why)
        q = np.asarray(joints, dtype=float).reshape(len(LEGS), 3)
        loads = np.asarray(loads, dtype=float)
        feet = np.array([k.fk(a) for k, a in zip(self.kin, q)])
        frames = np.array([k.foot_rotation(a) for k, a in zip(self.kin, q)])
        loaded = [m.update(STANCE, 0, 0.0, float(f)).contact
                  for m, f in zip(self.contact, loads)]
        if self._start is None or self._last_ns is None or stamp_ns <= self._last_ns:
            self._begin(stamp_ns, feet, loaded, imu)
        else:
            self._step(stamp_ns, feet, frames, loaded, loads, imu)
        self.counts.ticks += 1
        self._feet, self._loaded, self._loads, self._last_ns = feet, loaded, loads, stamp_ns
        self._frames = frames
        return self._estimate(stamp_ns, imu, loaded)

    def _begin(self, stamp_ns: int, feet: np.ndarray, loaded: Sequence[bool],
               imu: ImuReading) -> None:
        """The first tick (or a clock that went back): odom where base_link stands."""
        self._start = stamp_ns
        mode = self.values['attitude']
        if imu.quat is not None and mode != 'filter':
            r = quat_matrix(imu.quat)
            self._yaw0 = rot_z(yaw_of(r))
            self.rotation = self._yaw0.T @ r
        elif abs(np.linalg.norm(imu.accel) - G) < self.values['accel_gate']:
            self.rotation = tilt_from_accel(np.asarray(imu.accel, float))
        elif imu.quat is not None:      # no gravity read yet (a simulator's first tick)
            r = quat_matrix(imu.quat)
            self.rotation = rot_z(-yaw_of(r)) @ r
        else:
            self.rotation = np.eye(3)
        on = [i for i, yes in enumerate(loaded) if yes]
        height = -float(np.mean((self.rotation @ feet[on].T)[2])) if on else 0.0
        self.bias = np.zeros(3)
        self._bias_var = self._bias_prior()
        kf = self.kf
        kf.x = np.array([0.0, 0.0, height, 0.0, 0.0, 0.0])
        kf.P = np.diag([1e-6] * 3 + [1e-4] * 3)
        self.stance = ()
        self._moved = math.inf

    def _stance(self, feet: np.ndarray, loaded: Sequence[bool], loads: np.ndarray,
                turn_gyro: np.ndarray) -> Tuple[list, np.ndarray, Optional[np.ndarray]]:
        """The stance feet that did not slip, and the legs' turn dR_l (O2; None with fewer
        than 3 feet spanning a plane). A candidate is loaded at both ticks; with the gyro's
        turn over the tick, each gives the torso's displacement d_i = p_i(k-1) - dR p_i(k)
        (base_link of k-1) it implies; those farther than slip_tolerance from the candidates'
        median moved on the ground (slipped, or a foot lifting off still loaded) and are
        left out; two that disagree leave no stance. Each foot kept weighs its smaller load of
        the two ticks: a foot that lifts off or has just touched down, still sliding on the
        ground, carries little of the robot (Bloesch et al. weigh by the contact's certainty)."""
        idx = [i for i in range(len(LEGS)) if loaded[i] and self._loaded[i]]
        if not idx:
            return idx, np.zeros(0), None
        d = self._feet[idx] - feet[idx] @ turn_gyro.T
        far = _far_from_median(d.tolist(), self.values['slip_tolerance'])
        self.counts.slip_rejected += sum(far)
        idx = [] if len(idx) == 2 and any(far) else [i for i, f in zip(idx, far) if not f]
        w = np.minimum(loads[idx], self._loads[idx])
        if len(idx) < 3:
            return idx, w, None
        a, b = feet[idx], self._feet[idx]
        a0, b0 = a - w @ a / w.sum(), b - w @ b / w.sum()
        if np.linalg.svd(a0, compute_uv=False)[1] < 0.02:
            return idx, w, None                          # in a line: no turn from them
        return idx, w, kabsch(a0 * w[:, None], b0)

    def _step(self, stamp_ns: int, feet: np.ndarray, frames: np.ndarray,
              loaded: Sequence[bool], loads: np.ndarray, imu: ImuReading) -> None:
        v = self.values
        T = (stamp_ns - self._last_ns) * 1e-9
        gyro = np.asarray(imu.gyro, float) - self.bias
        idx, weights, turn = self._stance(feet, loaded, loads, so3_exp(gyro * T))
        self.stance = tuple(LEGS[i] for i in idx)
        self._moved = max(math.sqrt(x * x + y * y + z * z) for x, y, z in
                          (feet[idx] - self._feet[idx]).tolist()) if idx else math.inf
        previous = self.rotation
        mode = v['attitude'] if imu.quat is not None else 'filter'
        if mode == 'imu':
            self.rotation = self._yaw0.T @ quat_matrix(imu.quat)
        else:
            self.rotation = previous @ so3_exp(self._rate(T, turn, imu, mode == 'filter') * T)
        if mode == 'tilt':                  # the IMU's roll and pitch under our yaw
            r = quat_matrix(imu.quat)
            self.rotation = rot_z(yaw_of(self.rotation) - yaw_of(r)) @ r
        self._translate(T, idx, weights, feet, frames, previous, imu)

    def _rate(self, T: float, turn: Optional[np.ndarray], imu: ImuReading, tilt: bool
              ) -> np.ndarray:
        """The angular rate w of O4 (base_link), the bias updated by O5; the accelerometer's
        tilt error (O3) in it when `tilt`."""
        v = self.values
        w = np.asarray(imu.gyro, float) - self.bias                             # (O1)
        if turn is not None:
            self.counts.leg_rates += 1
            log = so3_log(turn)
            difference = log / T - w                                            # (O2)
            still = self._still(log)
            if np.linalg.norm(difference) > v['bias_gate'] and not still:
                return self._tilt(w, imu, tilt)     # slip, not a bias: the gyro alone
            gain = v['still_bias_gain'] if still else v['bias_gain']
            if self._bias_var is None:
                self.bias = self.bias - gain * difference * T                   # (O5)
            else:
                k = max(self._bias_var / (self._bias_var + v['leg_rate_noise'] ** 2),
                        gain * T)
                self.bias = self.bias - k * difference                          # (O5b)
                self._bias_var *= 1.0 - k
            self.bias = np.clip(self.bias, -v['bias_gate'], v['bias_gate'])
            w = w + (1.0 if still else v['leg_rate_gain']) * difference
        return self._tilt(w, imu, tilt)

    def _tilt(self, w: np.ndarray, imu: ImuReading, tilt: bool) -> np.ndarray:
        """w with the accelerometer's tilt error (O3) when `tilt`."""
        v, a = self.values, np.asarray(imu.accel, float)
        if tilt and abs(np.linalg.norm(a) - G) < v['accel_gate']:
            w = w + v['tilt_gain'] * cross(a / np.linalg.norm(a),
                                           self.rotation.T @ [0.0, 0.0, 1.0])     # (O3)
        return w

    def _bias_prior(self) -> Optional[float]:
        """P of O5b at the start: bias_prior^2, None when it is 0 (O5's gain alone)."""
        prior = self.values['bias_prior']
        return prior * prior if prior > 0 else None

    def _still(self, log: np.ndarray) -> bool:
        """All six feet on the ground and none moved (the legs' turn, its rotation vector
        `log`, below 0.01 deg, each foot within slip_tolerance / 10): the robot stands, the
        gyro reads its bias."""
        return len(self.stance) == len(LEGS) and log @ log < 3e-8 \
            and self._moved < self.values['slip_tolerance'] / 10

    def _translate(self, T: float, idx: Sequence[int], weights: np.ndarray, feet: np.ndarray,
                   frames: np.ndarray, previous: np.ndarray, imu: ImuReading) -> None:
        """The Kalman filter's predict (O7) and, with stance feet, update (O8)."""
        v, kf = self.values, self.kf
        eye = np.eye(3)
        F, B, Q = self._model(T)
        a = np.asarray(imu.accel, float)
        use = v['accel_prediction'] and abs(np.linalg.norm(a) - G) < v['accel_gate']
        kf.predict(F, B, previous @ a - [0.0, 0.0, G] if use else np.zeros(3), Q)    # (O7)
        if not idx:
            return
        w = weights / weights.sum()
        roll = sum(wi * so3_log(self.rotation @ frames[i] @ (previous @ self._frames[i]).T)
                   for wi, i in zip(w, idx))
        z = (previous @ (w @ self._feet[idx]) - self.rotation @ (w @ feet[idx])
             + self.foot_radius * cross(roll, (0.0, 0.0, 1.0))) / T                   # (O8)
        r = v['leg_velocity_std'] ** 2 * float(w @ w) * eye     # / n for n equal weights
        innovation = z - _H @ kf.x
        s = _H @ kf.P @ _H.T + r
        if float(innovation @ np.linalg.solve(s, innovation)) > v['innovation_gate']:
            self.counts.gated += 1
            return
        kf.update(z, _H, r)
        self.counts.updates += 1

    def _model(self, T: float) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
        """O7's F, B and Q for a period of T s (the same arrays for the same T: the filter
        only reads them)."""
        key = (T, self.values['accel_std'])
        if self._model_of is None or self._model_of[0] != key:
            eye = np.eye(3)
            g = np.vstack([T * T / 2 * eye, T * eye])         # B, and G of Q
            self._model_of = (key, np.block([[eye, T * eye], [np.zeros((3, 3)), eye]]), g,
                              self.values['accel_std'] ** 2 * g @ g.T)
        return self._model_of[1:]

    def _estimate(self, stamp_ns: int, imu: ImuReading, loaded: Sequence[bool]) -> Estimate:
        v, kf, r = self.values, self.kf, self.rotation
        elapsed = (stamp_ns - self._start) * 1e-9
        pose = np.zeros((6, 6))
        pose[:3, :3] = kf.P[:3, :3]
        pose[3, 3] = pose[4, 4] = v['tilt_std'] ** 2
        pose[5, 5] = max(v['yaw_drift'] ** 2 * elapsed, 1e-9)
        twist = np.zeros((6, 6))
        twist[:3, :3] = r.T @ kf.P[3:, 3:] @ r
        twist[3:, 3:] = v['gyro_std'] ** 2 * np.eye(3)
        return Estimate(stamp_ns, np.array(kf.x[:3], dtype=float), matrix_quat(r),
                        r.T @ kf.x[3:], np.asarray(imu.gyro, float) - self.bias, pose, twist,
                        self.stance, tuple(bool(x) for x in loaded))
