"""The paper's measures from recorded arrays (Sect. 4, Fig. 4-5); numpy only, no ROS.

Inputs are plain arrays taken from a run (bag or live): torso poses, foot ground truth and
leg states, all indexed by tick.
"""
from __future__ import annotations

from dataclasses import dataclass
import functools
import math
from typing import Dict, Optional, Sequence, Tuple

from hexapod_description.robot import load_robot, RobotParams
from hexapod_description.robot_state import quat_to_rpy, tilt
import numpy as np

from .falls import assess, body_clearance, FallCriteria, stood_up_index, Verdict
from .terrain import Terrain


def unwrapped_rpy(q: np.ndarray) -> np.ndarray:
    """quat_to_rpy along time (axis 0) with roll and yaw unwrapped: a flip reads 180 deg and
    more, not a jump to -180 (pitch, from arcsin, stays in [-90, 90] deg)."""
    rpy = quat_to_rpy(q)
    if len(rpy):
        rpy[:, 0] = np.unwrap(rpy[:, 0])
        rpy[:, 2] = np.unwrap(rpy[:, 2])
    return rpy


def travel(base_pos: np.ndarray, base_quat: np.ndarray) -> Tuple[float, float, float]:
    """(progress along the commanded direction, path length, net displacement) in m. The
    commanded direction is the torso's x axis at the start (the planner walks along +x of
    base_link); progress is signed: a robot that walks backwards has progress < 0."""
    p = np.asarray(base_pos, float)
    if len(p) < 2:
        return 0.0, 0.0, 0.0
    yaw0 = quat_to_rpy(np.asarray(base_quat, float)[0])[2]
    d = p[-1, :2] - p[0, :2]
    progress = float(d @ np.array([math.cos(yaw0), math.sin(yaw0)]))
    path = float(np.linalg.norm(np.diff(p[:, :2], axis=0), axis=1).sum())
    return progress, path, float(np.linalg.norm(d))


GRAVITY = 9.81      # m/s^2


def cost_of_transport(positive_work: float, mass: float, distance: float,
                      g: float = GRAVITY) -> float:
    """The dimensionless cost of transport: the joints' positive mechanical work (J) over the
    weight moved the distance walked, W+ / (m g d); nan when it did not move (d < 1 mm)."""
    if not (distance >= 1e-3 and mass > 0):
        return float('nan')
    return float(positive_work / (mass * g * distance))


def rms_about_mean(x: np.ndarray) -> float:
    x = np.asarray(x, float)
    return float(np.sqrt(np.mean((x - x.mean()) ** 2))) if len(x) else float('nan')


def peak_to_peak(x: np.ndarray) -> float:
    x = np.asarray(x, float)
    return float(x.max() - x.min()) if len(x) else float('nan')


def height_above_feet(base_pos: np.ndarray, foot_world: np.ndarray,
                      in_contact: np.ndarray) -> np.ndarray:
    """Torso height above the mean height of its feet in contact (m, per tick; nan at a tick
    with no foot in contact): the terrain-relative height. On a slope or stairs the torso's
    world height grows with the climb; its height above its own support does not."""
    z = np.asarray(base_pos, float)[:, 2]
    fz = np.asarray(foot_world, float)[:, :, 2]
    fc = np.asarray(in_contact, bool)
    n = fc.sum(axis=1)
    with np.errstate(invalid='ignore', divide='ignore'):
        ground = np.where(n > 0, (fz * fc).sum(axis=1) / np.maximum(n, 1), np.nan)
    return z - ground


def stance_slippage(foot_world: np.ndarray, in_contact: np.ndarray) -> np.ndarray:
    """Horizontal foot travel in world while in contact, per foot (m), summed over ticks.

    foot_world (T, 6, 3) ground-truth positions; in_contact (T, 6) bool ground-truth contact.
    A step counts when the foot is in contact at both of its ends.
    """
    p = np.asarray(foot_world, float)
    c = np.asarray(in_contact, bool)
    d = np.linalg.norm(np.diff(p[:, :, :2], axis=0), axis=-1)
    both = c[1:] & c[:-1]
    return (d * both).sum(axis=0)


def support_polygon_margin(points: np.ndarray, com: np.ndarray) -> float:
    """Static stability margin: signed distance from the CoM's ground projection to the
    nearest edge of the convex hull of the contact points (m); negative outside; NaN with
    fewer than 3 points (no support polygon)."""
    pts = np.asarray(points, float)[:, :2]
    if len(pts) < 3:
        return float('nan')
    hull = _convex_hull(pts)
    if len(hull) < 3:
        return float('nan')
    c = np.asarray(com, float)[:2]
    margin = float('inf')
    for i in range(len(hull)):
        a, b = hull[i], hull[(i + 1) % len(hull)]
        e = b - a
        n = np.array([e[1], -e[0]]) / np.linalg.norm(e)   # outward normal for CCW hull
        margin = min(margin, float(np.dot(a - c, n)))
    return margin


def _convex_hull(pts: np.ndarray) -> np.ndarray:
    """Andrew's monotone chain, counter-clockwise."""
    p = sorted(map(tuple, pts))
    if len(p) < 3:
        return np.array(p)

    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
    lower, upper = [], []
    for q in p:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], q) <= 0:
            lower.pop()
        lower.append(q)
    for q in reversed(p):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], q) <= 0:
            upper.pop()
        upper.append(q)
    return np.array(lower[:-1] + upper[:-1])


@dataclass
class RunMetrics:
    duration: float
    distance: float
    roll_rms_deg: float
    roll_p2p_deg: float
    pitch_rms_deg: float
    pitch_p2p_deg: float
    height_rms_mm: float
    height_p2p_mm: float
    slippage_mm: float
    early_touchdowns: int
    min_stability_margin_mm: float
    fell: bool
    fell_at: float = float('nan')     # s, sim time of the fall
    fell_how: str = ''    # 'tilt', 'upside down', 'body contact', 'never stood up' (falls.py)
    max_tilt_deg: float = 0.0
    progress: float = 0.0             # m along the commanded direction (signed)
    path_length: float = 0.0          # m, horizontal path of the torso
    touchdown_force_n: float = float('nan')   # median sampled load at early touchdowns (N)
    detection_latency_ms: float = float('nan')  # median: first crossing -> detecting tick
    detection_latency_p95_ms: float = float('nan')  # its 95th percentile
    feature_share: float = float('nan')     # of the feet in contact, those on the feature
    touchdown_peak_n: float = float('nan')    # median peak load in the detecting period (N)
    relative_height_rms_mm: float = float('nan')  # RMS of the height above the stance feet
    cost_of_transport: float = float('nan')   # W+ / (m g distance), from the settle time
    mean_abs_power_w: float = float('nan')    # the 18 joints' mean |torque x velocity| (W)
    halted_at: float = float('nan')   # s, when the planner's tip-over guard halted the walk
    mean_roll_deg: float = float('nan')     # the torso's mean attitude (ZYX, unwrapped):
    mean_pitch_deg: float = float('nan')    # how much it leans, where RMS says how it sways
    false_touchdowns: float = float('nan')  # early touchdowns with the foot off the ground
    stumbles: int = 0             # tilts and sags it came back from, before a fall (falls.py)
    tilt_stumbles: int = 0        # of which tilts beyond FallCriteria.tilt_deg
    stumble_peak_deg: float = float('nan')  # the largest tilt of those
    sags: int = 0                 # of which the body's clearance below FallCriteria.sag_mm
    sag_min_mm: float = float('nan')        # the least clearance in those
    min_clearance_mm: float = float('nan')  # the body's least clearance above the terrain
    measured_from: float = 0.0    # s: the settle time, or when a lying start stood up
    odom_drift_pct: float = float('nan')      # the odometry's drift (odometry.py): of the
    odom_yaw_deg_per_m: float = float('nan')  # distance walked, its heading per metre,
    odom_height_rms_mm: float = float('nan')  # its height error

    def as_dict(self) -> Dict[str, float]:
        return dict(self.__dict__)


def run_metrics(t: np.ndarray, base_pos: np.ndarray, base_quat: np.ndarray,
                foot_world: Optional[np.ndarray] = None,
                foot_contact: Optional[np.ndarray] = None, touchdowns: int = 0,
                settle: float = 0.0, criteria: FallCriteria = FallCriteria(),
                touchdown_forces: Sequence[float] = (),
                detections: Sequence[Tuple[float, float]] = (),
                joint_work: Optional[Tuple[np.ndarray, np.ndarray, np.ndarray]] = None,
                mass: float = 0.0, terrain: Optional[Terrain] = None,
                lying: bool = False, features: Optional[Terrain] = None) -> RunMetrics:
    """The report's row for one run. Measures from `settle` s on (the stand-up transient),
    or with `lying` (a lying start) from when it stood up (falls.stood_up_index).

    Angles are unwrapped (quat_to_rpy, then np.unwrap); `distance` is the net horizontal
    displacement, `progress` the displacement along the commanded direction, `path_length`
    the torso's horizontal path; `relative_height_rms_mm` the RMS of the torso's height above
    its feet in contact (height_above_feet: the height measure for slopes and stairs,
    where the world height grows with the climb). The stability margin is over the support
    polygon of the feet MuJoCo reports in contact (ground truth), at ticks with at least three
    of them. Falls and stumbles: falls.py, over `terrain` (the scene's boxes; None: flat).
    touchdown_forces: the load each leg measured on the tick it detected an early touchdown
    (the threshold is crossed somewhere within the tick before: what the sampled detection
    sees of the paper's 1.0 N); detections: (latency s from the load's first crossing of the
    threshold to the detecting tick, peak load N over that period), from the simulator's
    physics steps (/sim/foot_loads). joint_work: (tick stamps s, positive J, absolute J) of
    each control period (/sim/joint_work: the work over the period ending at the stamp), with
    the robot's `mass` (kg): the cost of transport over the distance walked from `settle` on,
    and the mean absolute joint power. features: the scene's feature (_feature_share)."""
    t = np.asarray(t, float)
    start, never = _measured_from(t, base_pos, settle, lying, criteria)
    sel = t >= start
    pos = np.asarray(base_pos, float)[sel]
    quat = np.asarray(base_quat, float)[sel]
    rpy = np.degrees(unwrapped_rpy(quat))
    fw = fc = None
    if foot_world is not None and foot_contact is not None:
        fw = np.asarray(foot_world, float)[sel]
        fc = np.asarray(foot_contact, bool)[sel]
    slip, margin, rel = _feet_measures(pos, fw, fc)
    verdict = _verdict(t[sel], pos, quat, fw, terrain, criteria, never)
    progress, path, net = travel(pos, quat)
    cot, power = _effort(t[sel], joint_work, mass, net)
    return RunMetrics(
        duration=float(t[-1] - t[0]) if len(t) else 0.0,
        distance=net,
        roll_rms_deg=rms_about_mean(rpy[:, 0]), roll_p2p_deg=peak_to_peak(rpy[:, 0]),
        pitch_rms_deg=rms_about_mean(rpy[:, 1]), pitch_p2p_deg=peak_to_peak(rpy[:, 1]),
        height_rms_mm=rms_about_mean(pos[:, 2]) * 1e3,
        height_p2p_mm=peak_to_peak(pos[:, 2]) * 1e3,
        slippage_mm=slip, early_touchdowns=int(touchdowns),
        min_stability_margin_mm=margin,
        max_tilt_deg=float(np.degrees(tilt(quat)).max()) if len(quat) else 0.0,
        progress=progress, path_length=path,
        touchdown_force_n=_median(touchdown_forces), **_detection_fields(detections),
        relative_height_rms_mm=rel,
        cost_of_transport=cot, mean_abs_power_w=power,
        mean_roll_deg=float(rpy[:, 0].mean()) if len(rpy) else float('nan'),
        mean_pitch_deg=float(rpy[:, 1].mean()) if len(rpy) else float('nan'),
        measured_from=start, feature_share=_feature_share(fw, fc, features),
        **_verdict_fields(verdict))


@functools.lru_cache(maxsize=1)
def _robot() -> RobotParams:
    """The packaged robot (read once): its body's shape and heights."""
    return load_robot()


def _measured_from(t: np.ndarray, base_pos: np.ndarray, settle: float, lying: bool,
                   criteria: FallCriteria) -> Tuple[float, bool]:
    """(the time the measures start, whether a lying start never stood up): `settle`, or a
    lying start's stand-up (falls.stood_up_index), whichever is later."""
    if not lying or not len(t):
        return settle, False
    k = stood_up_index(base_pos, _robot(), criteria)
    if k is None:
        return settle, True
    return max(settle, float(t[k])), False


def _verdict(t: np.ndarray, pos: np.ndarray, quat: np.ndarray, fw: Optional[np.ndarray],
             terrain: Optional[Terrain], criteria: FallCriteria, never: bool) -> Verdict:
    """falls.assess over the measured ticks; a lying start that never stood up fell at its
    first measured tick."""
    if not len(t):
        return Verdict(float('nan'), '', (), float('nan'))
    ground = terrain or Terrain.flat()
    clear = body_clearance(_robot(), ground, pos, quat, fw)
    verdict = assess(t, quat, clear, criteria, np.degrees(ground.inclination(pos)))
    if never:
        return Verdict(float(t[0]), 'never stood up', (), verdict.min_clearance_mm)
    return verdict


def _verdict_fields(v: Verdict) -> Dict[str, object]:
    tilts, sags = v.of('tilt'), v.of('sag')
    return dict(fell=not math.isnan(v.fell_at), fell_at=v.fell_at, fell_how=v.fell_how,
                stumbles=len(v.stumbles), tilt_stumbles=len(tilts),
                stumble_peak_deg=max((e.peak for e in tilts), default=float('nan')),
                sags=len(sags), sag_min_mm=min((e.peak for e in sags), default=float('nan')),
                min_clearance_mm=v.min_clearance_mm)


def _feet_measures(pos: np.ndarray, fw: Optional[np.ndarray], fc: Optional[np.ndarray]
                   ) -> Tuple[float, float, float]:
    """(stance slippage mm, least stability margin mm, RMS height above the stance feet mm)
    from the feet's ground truth (NaN without it)."""
    if fw is None or fc is None:
        return float('nan'), float('nan'), float('nan')
    slip = float(stance_slippage(fw, fc).sum() * 1e3)
    margins = [support_polygon_margin(fw[k][fc[k]], pos[k]) for k in range(len(fw))]
    valid = [m for m in margins if not np.isnan(m)]
    margin = float(np.min(valid) * 1e3) if valid else float('nan')
    h = height_above_feet(pos, fw, fc)
    return slip, margin, rms_about_mean(h[np.isfinite(h)]) * 1e3


def _effort(t: np.ndarray, joint_work: Optional[Tuple[np.ndarray, np.ndarray, np.ndarray]],
            mass: float, distance: float) -> Tuple[float, float]:
    """(cost of transport, mean absolute joint power W) over the ticks `t` (from the settle
    time on) of the joint work per control period (NaN without it)."""
    if joint_work is None or not len(joint_work[0]) or not len(t):
        return float('nan'), float('nan')
    wt, wpos, wabs = (np.asarray(a, float) for a in joint_work)
    window = wt > t[0] + 1e-9          # the periods that end after the settle time
    span = float(t[-1] - t[0])
    cot = cost_of_transport(float(wpos[window].sum()), mass, distance)
    return cot, float(wabs[window].sum() / span) if span > 0 else float('nan')


def _detection_fields(detections: Sequence[Tuple[float, float]]) -> Dict[str, float]:
    """The detections' latency (median, 95th percentile, ms) and their median peak load."""
    ms = [d[0] * 1e3 for d in detections]
    return dict(detection_latency_ms=_median(ms),
                detection_latency_p95_ms=float(np.percentile(ms, 95)) if ms else float('nan'),
                touchdown_peak_n=_median([d[1] for d in detections]))


def _feature_share(fw: Optional[np.ndarray], fc: Optional[np.ndarray],
                   features: Optional[Terrain]) -> float:
    """Of the measured window's (tick, foot in contact) pairs, the share with the foot over
    the feature (terrain_of(..., features=True)): 0 on flat ground, NaN without feet."""
    if fw is None or fc is None or not fc.any() or features is None:   # (None: unknown,
        return float('nan')                                             # an MJCF file)
    if not len(features.centres):
        return 0.0
    return float(features.covers(fw[fc]).mean())


def _median(x: Sequence[float]) -> float:
    return float(np.median(x)) if len(x) else float('nan')
