"""Falls, stumbles and recoveries told apart, from the simulator's ground truth; numpy only.

A fall is the robot down; a stumble is a tilt or a sag it came back from. From the torso's
pose (/body/pose), its feet (/sim/feet) and the terrain under them (terrain.py, the scene's
boxes), per tick:

- the body's clearance: the least height above the terrain beneath of the torso's underside
  (its cylinder's bottom disc, sampled at the centre, a ring at half the radius and the rim)
  and of its upper legs (coxa and femur capsules, radius below their axis at each link's
  middle and end; the joint angles from the feet by the paper's IK, eqs. 1-4). The tibia
  is the foot's link: it brushes step edges while the robot walks on, and is left out;
- the tilt: the angle between the torso's z axis and the world's (robot_state.tilt), less
  the inclination of the terrain under the torso (terrain.Terrain.inclination: a ramp's
  slope, 0 on level ground): a robot standing parallel to a 35 deg slope is not tilted 35
  deg from where it stands, and one that levels itself there is not tilted the other way.

The verdicts (thresholds in FallCriteria, their reasons in docs/falls.md):

- **upside down**: the tilt from the world's z axis beyond 90 deg at any tick: a fall at
  that tick;
- **tilt**: a tilt beyond `tilt_deg` starts an excursion; it is a stumble (its peak
  counted) if the tilt comes back within `upright_deg` of the tilt the robot walked at
  before (the median over `baseline_s` before the excursion; at most `tilt_deg`) within
  `recover_s`, else a fall at the excursion's first tick;
- **body contact**: the clearance at or below `contact_mm` for `contact_s` or longer: a fall
  at the contact's first tick;
- **sag**: the clearance below `sag_mm` and back above `sag_mm + sag_release_mm` (its least
  clearance counted): a stumble, or still sagging at the end; a sag is never a fall by
  itself (a crouch whose body does not touch walks on).

A tilt excursion still on when the run ends, shorter than `recover_s`, is a fall if the run
ends tilted beyond `tilt_deg` (the run cannot say it would have recovered); a contact still
on, shorter than `contact_s`, is not (a belly that scrapes touches for fractions of a second
at every step: one of those is no sustained contact). Events after a fall are not counted.
A lying start's measures begin when it stood up: the first tick its torso has risen
`stood_fraction` of the way from lying to standing (robot.yaml's heights); one that never
does fell at its start.
"""
from __future__ import annotations

from dataclasses import dataclass
import math
from typing import List, Optional, Tuple

from hexapod_description.kinematics import hexapod_kinematics
from hexapod_description.robot import LEGS, RobotParams
from hexapod_description.robot_state import tilt
import numpy as np

from .terrain import rotation_matrices, Terrain


@dataclass(frozen=True)
class FallCriteria:
    """The thresholds of the verdicts (module docstring; reasons: docs/falls.md)."""

    tilt_deg: float = 30.0         # a tilt beyond: an excursion (a stumble or a fall)
    upright_deg: float = 5.0       # back within this of the tilt before: recovered
    recover_s: float = 3.0         # ... within this long (1.5 gait cycles)
    baseline_s: float = 2.0        # the tilt before: its median over this long
    upside_down_deg: float = 90.0
    contact_mm: float = 5.0        # the body this near the terrain: touching it
    contact_s: float = 2.0         # touching this long (a gait cycle): down
    sag_mm: float = 40.0           # the body's clearance below this: a sag
    sag_release_mm: float = 10.0   # a sag ends this far above sag_mm (no chatter)
    stood_fraction: float = 0.9    # a lying start stood up once risen this share


@dataclass(frozen=True)
class Event:
    """A stumble (or the excursion or contact that was a fall): its kind ('tilt', 'sag'),
    first tick's time (s), end (s; nan: still on at the end of the run) and peak (the
    largest tilt, deg; the least clearance, mm)."""

    kind: str
    start: float
    end: float
    peak: float


@dataclass(frozen=True)
class Verdict:
    """A run's falls and stumbles: when and how it fell (nan, '': it did not), the stumbles
    before the fall, the least body clearance (mm)."""

    fell_at: float
    fell_how: str
    stumbles: Tuple[Event, ...]
    min_clearance_mm: float

    def of(self, kind: str) -> List[Event]:
        return [e for e in self.stumbles if e.kind == kind]


@dataclass(frozen=True)
class BodyShape:
    """What of the robot may not touch the terrain: the torso's bottom disc in base_link
    (points (P, 3)) and the upper legs' capsules (radius)."""

    disc: np.ndarray
    leg_radius: float

    @classmethod
    def of(cls, robot: RobotParams) -> 'BodyShape':
        r, z = robot.body_radius, -robot.body_thickness / 2
        rim = np.linspace(0.0, 2 * math.pi, 12, endpoint=False)
        ring = np.linspace(0.0, 2 * math.pi, 8, endpoint=False)
        pts = [(0.0, 0.0, z)] + [(r / 2 * math.cos(a), r / 2 * math.sin(a), z) for a in ring] \
            + [(r * math.cos(a), r * math.sin(a), z) for a in rim]
        return cls(np.array(pts), max(robot.coxa.radius, robot.femur.radius))


def leg_points(robot: RobotParams, feet_base: np.ndarray) -> np.ndarray:
    """The upper legs' axis points in base_link (T, 6 x 4, 3): each coxa's and femur's middle
    and end, the joint angles from the feet (T, 6, 3) by the IK (eqs. 1-4, which place the
    foot tip; the ground-truth foot gives back the joints' angles)."""
    kin = hexapod_kinematics(robot)
    out = []
    for k, leg in enumerate(LEGS):
        q = kin[leg].ik(feet_base[:, k]).angles
        t1, t2 = q[:, 0], q[:, 1]
        a = kin[leg].mount_angle + t1
        u = np.stack([np.cos(a), np.sin(a), np.zeros_like(a)], -1)      # along the coxa
        femur = np.cos(t2)[:, None] * u + np.stack([0 * a, 0 * a, np.sin(t2)], -1)
        ctr = kin[leg].mount + kin[leg].l1 * u
        for p in (kin[leg].mount + kin[leg].l1 / 2 * u, ctr, ctr + kin[leg].l2 / 2 * femur,
                  ctr + kin[leg].l2 * femur):
            out.append(p)
    return np.stack(out, axis=1)


def body_clearance(robot: RobotParams, terrain: Terrain, base_pos: np.ndarray,
                   base_quat: np.ndarray, foot_world: Optional[np.ndarray] = None
                   ) -> np.ndarray:
    """The body's clearance above the terrain beneath it (m, per tick; the module's first
    item); without the feet, the torso's underside alone."""
    pos = np.asarray(base_pos, float)
    rot = rotation_matrices(np.asarray(base_quat, float))              # base -> world
    shape = BodyShape.of(robot)
    disc = np.einsum('tij,pj->tpi', rot, shape.disc) + pos[:, None]
    clear = (disc[..., 2] - terrain.height(disc)).min(axis=1)
    if foot_world is None:
        return clear
    feet_base = np.einsum('tji,tkj->tki', rot, np.asarray(foot_world, float) - pos[:, None])
    legs = np.einsum('tij,tpj->tpi', rot, leg_points(robot, feet_base)) + pos[:, None]
    legs_clear = (legs[..., 2] - terrain.height(legs)).min(axis=1) - shape.leg_radius
    return np.minimum(clear, legs_clear)


def stood_up_index(base_pos: np.ndarray, robot: RobotParams,
                   criteria: FallCriteria = FallCriteria()) -> Optional[int]:
    """A lying start's first tick at which the torso has risen `stood_fraction` of the way
    from the lying height to the standing one (None: it never did)."""
    z = np.asarray(base_pos, float)[:, 2]
    rise = criteria.stood_fraction * (robot.standing_body_height - robot.lying_body_height)
    up = np.flatnonzero(z - z[0] >= rise) if len(z) else np.array([], int)
    return int(up[0]) if len(up) else None


def _runs(mask: np.ndarray) -> List[Tuple[int, int]]:
    """[first, end) index pairs of the runs of True in mask."""
    edges = np.flatnonzero(np.diff(np.r_[False, mask, False].astype(int)))
    return list(zip(edges[::2].tolist(), edges[1::2].tolist()))


def tilt_events(t: np.ndarray, tilt_deg: np.ndarray, c: FallCriteria = FallCriteria()
                ) -> Tuple[List[Event], Optional[int]]:
    """The tilt's excursions beyond c.tilt_deg that it recovered from, and the first tick of
    the one it did not (None: it recovered from all)."""
    events: List[Event] = []
    k, n = 0, len(t)
    above = tilt_deg > c.tilt_deg
    while k < n:
        if not above[k]:
            k += 1
            continue
        before = tilt_deg[(t >= t[k] - c.baseline_s) & (t < t[k])]
        base = float(np.median(before)) if len(before) else 0.0
        level = min(base + c.upright_deg, c.tilt_deg)
        back = np.flatnonzero(tilt_deg[k:] <= level)
        end = k + int(back[0]) if len(back) else None
        if end is None or t[end] - t[k] > c.recover_s:
            late = end is None and t[-1] - t[k] <= c.recover_s and not above[-1]
            if not late:
                return events, k
        stop = n if end is None else end
        events.append(Event('tilt', float(t[k]), float('nan') if end is None else
                            float(t[end]), float(tilt_deg[k:stop].max())))
        k = stop
    return events, None


def clearance_events(t: np.ndarray, clear_mm: np.ndarray, c: FallCriteria = FallCriteria()
                     ) -> Tuple[List[Event], Optional[int]]:
    """The sags (clearance below c.sag_mm, ended above it by c.sag_release_mm), and the first
    tick of the body's first sustained contact with the terrain (None: none)."""
    fall = None
    for a, b in _runs(clear_mm <= c.contact_mm):
        lasted = (t[b] if b < len(t) else t[-1]) - t[a]
        if lasted >= c.contact_s:
            fall = a
            break
    events: List[Event] = []
    k, n = 0, len(t)
    while k < n and (fall is None or k < fall):
        if clear_mm[k] >= c.sag_mm:
            k += 1
            continue
        up = np.flatnonzero(clear_mm[k:] >= c.sag_mm + c.sag_release_mm)
        stop = n if not len(up) else k + int(up[0])
        if fall is None or stop <= fall:
            events.append(Event('sag', float(t[k]), float(t[stop]) if stop < n else
                                float('nan'), float(clear_mm[k:stop].min())))
        k = stop
    return events, fall


def assess(t: np.ndarray, base_quat: np.ndarray, clearance: Optional[np.ndarray],
           criteria: FallCriteria = FallCriteria(),
           incline_deg: Optional[np.ndarray] = None) -> Verdict:
    """The run's verdict from its ticks' times, torso attitude and body clearance (m; None
    when the terrain is not known: the tilt alone), the tilt less the terrain's inclination
    under the torso (deg per tick; None: level)."""
    t = np.asarray(t, float)
    if not len(t):
        return Verdict(float('nan'), '', (), float('nan'))
    ang = np.degrees(tilt(np.asarray(base_quat, float)))
    rel = ang if incline_deg is None else ang - np.asarray(incline_deg, float)
    tilts, tilt_fall = tilt_events(t, rel, criteria)
    flips = np.flatnonzero(ang > criteria.upside_down_deg)
    flip = int(flips[0]) if len(flips) else None
    falls = [(tilt_fall, 1, 'tilt'), (flip, 0, 'upside down')]
    sags: List[Event] = []
    least = float('nan')
    if clearance is not None:
        mm = np.asarray(clearance, float) * 1e3
        sags, contact = clearance_events(t, mm, criteria)
        falls.append((contact, 2, 'body contact'))
        least = float(mm.min())
    hits = sorted((k, order, how) for k, order, how in falls if k is not None)
    if not hits:
        return Verdict(float('nan'), '', tuple(sorted(tilts + sags, key=lambda e: e.start)),
                       least)
    k, _, how = hits[0]
    before = [e for e in tilts + sags if e.start < t[k]]
    return Verdict(float(t[k]), how, tuple(sorted(before, key=lambda e: e.start)), least)
