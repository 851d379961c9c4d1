"""The paper's measures from recorded arrays (Sect. 4, Fig. 4-5); numpy only, no ROS.

Inputs are plain arrays taken from a run (bag or live): torso poses, foot ground truth and
leg states, all indexed by tick.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Dict, Mapping, Optional, Sequence

import numpy as np


def quat_to_rpy(q: np.ndarray) -> np.ndarray:
    """(..., 4) quaternions w x y z -> (..., 3) roll, pitch, yaw (rad), ZYX convention."""
    q = np.asarray(q, float)
    w, x, y, z = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    roll = np.arctan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y))
    pitch = np.arcsin(np.clip(2 * (w * y - z * x), -1.0, 1.0))
    yaw = np.arctan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
    return np.stack([roll, pitch, yaw], axis=-1)


def rms_about_mean(x: np.ndarray) -> float:
    x = np.asarray(x, float)
    return float(np.sqrt(np.mean((x - x.mean()) ** 2))) if len(x) else float('nan')


def peak_to_peak(x: np.ndarray) -> float:
    x = np.asarray(x, float)
    return float(x.max() - x.min()) if len(x) else float('nan')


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

    def as_dict(self) -> Dict[str, float]:
        return dict(self.__dict__)


def run_metrics(t: np.ndarray, base_pos: np.ndarray, base_quat: np.ndarray,
                foot_world: Optional[np.ndarray] = None,
                foot_contact: Optional[np.ndarray] = None,
                touchdowns: int = 0, settle: float = 0.0,
                fall_height: float = 0.06) -> RunMetrics:
    """The report's row for one run. Measures from `settle` s on (the stand-up transient)."""
    t = np.asarray(t, float)
    sel = t >= settle
    pos = np.asarray(base_pos, float)[sel]
    rpy = np.degrees(quat_to_rpy(np.asarray(base_quat, float)[sel]))
    slip, margin = float('nan'), float('nan')
    if foot_world is not None and foot_contact is not None:
        fw = np.asarray(foot_world, float)[sel]
        fc = np.asarray(foot_contact, bool)[sel]
        slip = float(stance_slippage(fw, fc).sum() * 1e3)
        margins = [support_polygon_margin(fw[k][fc[k]], pos[k]) for k in range(len(fw))]
        valid = [m for m in margins if not np.isnan(m)]
        margin = float(np.min(valid) * 1e3) if valid else float('nan')
    return RunMetrics(
        duration=float(t[-1] - t[0]) if len(t) else 0.0,
        distance=float(np.linalg.norm(pos[-1, :2] - pos[0, :2])) if len(pos) else 0.0,
        roll_rms_deg=rms_about_mean(rpy[:, 0]), roll_p2p_deg=peak_to_peak(rpy[:, 0]),
        pitch_rms_deg=rms_about_mean(rpy[:, 1]), pitch_p2p_deg=peak_to_peak(rpy[:, 1]),
        height_rms_mm=rms_about_mean(pos[:, 2]) * 1e3,
        height_p2p_mm=peak_to_peak(pos[:, 2]) * 1e3,
        slippage_mm=slip, early_touchdowns=int(touchdowns),
        min_stability_margin_mm=margin,
        fell=bool(len(pos) and pos[:, 2].min() < fall_height),
    )


def tripod_alternation(contact: Mapping[str, Sequence[bool]],
                       mid_swing: Mapping[str, Sequence[bool]],
                       tripods: Sequence[Sequence[str]]) -> float:
    """Fraction of the ticks with a tripod in mid-swing at which none of its feet touches
    while every foot of the other tripod does (per-leg bool sequences, one per tick)."""
    n = len(next(iter(contact.values())))
    good = total = 0
    for k in range(n):
        for a, b in ((tripods[0], tripods[1]), (tripods[1], tripods[0])):
            if all(mid_swing[leg][k] for leg in a):
                total += 1
                good += (not any(contact[leg][k] for leg in a)) and all(
                    contact[leg][k] for leg in b)
    return good / total if total else 0.0
