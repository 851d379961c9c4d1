"""Gait scheduling and foot trajectories of the high-level layer (Sect. 3); no ROS.

A gait is a sequence of leg groups that swing in turn. Within one cycle of length
swing_period + stance_period, group g lifts off at g * cycle / n_groups and swings for
swing_period; the rest of the cycle it stands. Swing follows a degree-5 Bezier curve from
lift-off to the next foothold reaching the step height; stance is the linear motion of
eq. (5), p(t) = p0 + (S / T) t, from the foothold to the lift-off point.
"""
from __future__ import annotations

from dataclasses import dataclass, replace
import math
from typing import Callable, Dict, Mapping, Optional, Sequence, Tuple

from hexapod_description.robot import STANCE, SWING, TRIPODS
import numpy as np


GAITS: Dict[str, Tuple[Tuple[str, ...], ...]] = {
    # the paper's gait: two tripods alternate
    'tripod': TRIPODS,
    # one side's legs in a wave, the other side half a cycle later (OpenSHC's ripple order)
    'ripple': (('lr', 'rf'), ('lm', 'rr'), ('lf', 'rm')),
    # one leg at a time, back to front, right then left
    'wave': (('rr',), ('rm',), ('rf',), ('lr',), ('lm',), ('lf',)),
}


MAX_STROKE = 0.1    # m, the longest step stroke (the stroke parameter's bound and /cmd_vel's)
# a halted walk (GaitPlanner.halt): every foot put down in HALT_SETTLE s, then the torso
# lowered by HALT_LOWER m in HALT_LOWER_TIME s
HALT_SETTLE, HALT_LOWER, HALT_LOWER_TIME = 0.5, 0.03, 1.0


@dataclass(frozen=True)
class GaitParams:
    """Gait timing and step shape (s, m). stance_period 0 means (n_groups - 1) *
    swing_period, the smallest stance that keeps one group swinging at a time."""

    gait: str = 'tripod'
    swing_period: float = 1.0
    stance_period: float = 1.0
    step_height: float = 0.06
    stroke: float = 0.015
    start_time: float = 0.0

    def validate(self) -> 'GaitParams':
        if self.gait not in GAITS:
            raise ValueError(f'gait must be one of {", ".join(GAITS)}, got {self.gait!r}')
        for name in ('swing_period', 'stance_period', 'step_height', 'stroke', 'start_time'):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and math.isfinite(v)) or v < 0:
                raise ValueError(f'{name} must be a finite number >= 0, got {v!r}')
        if self.swing_period <= 0:
            raise ValueError('swing_period must be > 0')
        n = len(GAITS[self.gait])
        if self.stance_period and self.stance_period < (n - 1) * self.swing_period - 1e-9:
            raise ValueError(f'{self.gait}: stance_period must be >= {n - 1} x swing_period '
                             f'({(n - 1) * self.swing_period:g} s) or 0 for that value, so that '
                             f'only one group swings at a time')
        return self

    @property
    def stance(self) -> float:
        n = len(GAITS[self.gait])
        return self.stance_period or (n - 1) * self.swing_period

    @property
    def cycle(self) -> float:
        return self.swing_period + self.stance


@dataclass(frozen=True)
class PhaseInfo:
    phase: int             # SWING or STANCE
    progress: float        # 0..1 within the phase
    index: int             # phases since the start (changes exactly when a new phase begins)
    duration: float        # s


def leg_offsets(gait: str) -> Dict[str, int]:
    """Group index of each leg."""
    return {leg: g for g, group in enumerate(GAITS[gait]) for leg in group}


_OFFSETS = {gait: leg_offsets(gait) for gait in GAITS}


def phase_of(params: GaitParams, leg: str, t: float) -> PhaseInfo:
    """Phase of a leg at time t. Before start_time, and from it until a leg's first lift-off,
    the leg stands."""
    n = len(GAITS[params.gait])
    g = _OFFSETS[params.gait][leg]
    cycle, sw, st = params.cycle, params.swing_period, params.stance
    lift0 = params.start_time + g * cycle / n        # this leg's first lift-off
    if t < lift0:
        # initial stance, from the start of the run to the first lift-off
        dur = lift0 if lift0 > 0 else 1.0
        return PhaseInfo(STANCE, min(max(t / dur, 0.0), 1.0), 0, dur)
    tau = t - lift0
    k = int(math.floor(tau / cycle + 1e-12))
    r = tau - k * cycle
    if r < sw:
        return PhaseInfo(SWING, r / sw, 1 + 2 * k, sw)
    return PhaseInfo(STANCE, (r - sw) / st, 2 + 2 * k, st)


def smoothstep(s: float) -> float:
    """3 s^2 - 2 s^3 on [0, 1] (0 before, 1 after)."""
    s = min(max(s, 0.0), 1.0)
    return s * s * (3.0 - 2.0 * s)


def smoothstep_rate(s: float) -> float:
    """d/ds of smoothstep."""
    return 6.0 * s * (1.0 - s) if 0.0 < s < 1.0 else 0.0


_COMB = {n: [math.comb(n, i) for i in range(n + 1)] for n in range(1, 8)}


def bezier(points: np.ndarray, s: float) -> np.ndarray:
    """Bezier curve of the control points (n+1, 3) at s in [0, 1] (Bernstein form)."""
    n = len(points) - 1
    comb = _COMB.get(n) or [math.comb(n, i) for i in range(n + 1)]
    w = np.array([c * s ** i * (1 - s) ** (n - i) for i, c in enumerate(comb)])
    return w @ points


def _within(p: np.ndarray, centre: np.ndarray, radius: float) -> np.ndarray:
    """p, or the point of the sphere (centre, radius) on the way to it when p is outside."""
    d = p - centre
    n = math.sqrt(float(d @ d))
    return p if n <= radius else centre + d * (radius / n)


def swing_control_points(lift_off: np.ndarray, touchdown: np.ndarray, step_height: float,
                         stance_velocity: np.ndarray, swing_period: float) -> np.ndarray:
    """Degree-5 Bezier control points of a swing.

    The end points are the lift-off and touchdown positions; P1 and P4 make the foot's
    velocity at both ends equal the stance velocity (no jerk in x/y at lift-off and
    touchdown) with zero vertical speed; P2 and P3 at 1.6 x step_height above the end points
    put the apex (s = 0.5) exactly step_height above them (Bernstein weights 10/32 each).
    """
    (x0, y0, z0), (x5, y5, z5) = (np.asarray(p, float).tolist() for p in (lift_off, touchdown))
    vx, vy, _ = (x * swing_period / 5.0 for x in np.asarray(stance_velocity, float).tolist())
    up = 1.6 * step_height
    # numpy's element operations, in plain floats: v = (vx, vy, 0), up = (0, 0, 1.6 h)
    return np.array([[x0, y0, z0], [x0 + vx, y0 + vy, z0 + 0.0], [x0 + 0.0, y0 + 0.0, z0 + up],
                     [x5 + 0.0, y5 + 0.0, z5 + up], [x5 - vx, y5 - vy, z5 - 0.0], [x5, y5, z5]])


@dataclass
class FootTarget:
    """What the planner sends a leg for one tick (LegTarget without the header)."""

    phase: int
    progress: float
    index: int
    duration: float
    position: np.ndarray
    phase_end: np.ndarray
    stance_velocity: np.ndarray
    step_height: float
    stroke: float


class GaitPlanner:
    """Per-leg nominal foot trajectories from the schedule and the body velocity command.

    The body velocity (vx, vy, wz) in base_link sets each leg's stroke vector
    S = (v + w x r_home) * T_stance; by default (no command) the paper's straight walk along
    +x with stroke `params.stroke`. Every stance foot moves at -S / T_stance (eq. 5), so all
    stance feet agree and none is dragged; a swing goes to the foothold home + S / 2. A new
    command takes effect for each leg at its next lift-off, so trajectories stay continuous.
    Before start_time every foot stands at home.

    With posture control (posture.py, beyond the paper) the node calls move_feet every tick:
    each stance foot, and each swing's foothold, is moved by the torso's twist (P5), the
    targets' stance velocities include it, and set_walk_plane puts each new swing's foothold
    on the walk plane. Without those calls the trajectories are the paper's, bit for bit.
    halt (the tip-over guard) ends the walk: every foot stands from then on. request_gait
    switches the gait at the next moment every foot is on the ground.
    """

    def __init__(self, params: GaitParams, home: Mapping[str, Sequence[float]]) -> None:
        self.params = params.validate()
        self.home = {leg: np.asarray(p, float) for leg, p in home.items()}
        self.velocity = (params.stroke / self.params.stance, 0.0, 0.0)
        self._foot_velocity: Optional[Callable[[np.ndarray], np.ndarray]] = None
        self._plane: Optional[Callable[[float, float], float]] = None
        self.halted_at: Optional[float] = None
        self.footprint_yaw = 0.0     # rad: new footholds turned by -yaw (a yawed body pose)
        self.swing_rise = 0.0        # m: new swings lift this much more (stride adaptation)
        # leg -> (mount, radius): every target, and a foothold on the walk plane, kept within
        # it (body.py: what the leg takes)
        self.reach: Dict[str, Tuple[np.ndarray, float]] = {}
        self.switch: Optional[Tuple[str, float]] = None    # (gait, at t) requested
        self._index_base = 0         # phase indices of the gaits before a switch
        self.reset()

    def reset(self) -> None:
        """Forget every leg's phase (e.g. after the clock went backwards)."""
        self._legs: Dict[str, dict] = {
            leg: dict(index=-1, start=h.copy(), end=h.copy(), stroke=self._stroke_of(leg),
                      shift=np.zeros(3), position=h.copy(), phase=STANCE, rise=0.0)
            for leg, h in self.home.items()}

    def request_gait(self, gait: str, now: float) -> float:
        """Switch to `gait` at the first moment from `now` at which every foot is on the
        ground: a boundary of the schedule, where one group ends its swing and the next would
        start its own (or `now`, before the walk starts). The new gait keeps the swing period,
        step height and body velocity; its stance is the configured one if long enough for
        one group to swing at a time, else the shortest that is. Returns the switch time;
        ValueError for an unknown gait, or one whose stroke at this velocity would exceed
        MAX_STROKE. The gait walked now cancels a pending switch (the walk stays as it is)."""
        if gait not in GAITS:
            raise ValueError(f'gait must be one of {", ".join(GAITS)}, got {gait!r}')
        p = self.params
        if gait == p.gait:
            self.switch = None
            return now
        step = p.cycle / len(GAITS[p.gait])
        at = now if now <= p.start_time else \
            p.start_time + math.ceil((now - p.start_time) / step - 1e-9) * step
        new = self._switched(gait, at)
        longest = max(float(np.linalg.norm(self._stroke_of(leg, new))) for leg in self.home)
        if longest > MAX_STROKE:
            raise ValueError(f'{gait}: the body velocity needs a {longest:.3g} m stroke with '
                             f'a {new.stance:g} s stance; at most {MAX_STROKE:g} m')
        self.switch = (gait, at)
        return at

    def _switched(self, gait: str, at: float) -> GaitParams:
        p = self.params
        n = len(GAITS[gait])
        stance = p.stance if p.stance >= (n - 1) * p.swing_period - 1e-9 else 0.0
        return replace(p, gait=gait, stance_period=stance, start_time=at).validate()

    def _do_switch(self) -> None:
        """The requested gait from its switch time: every foot starts its new schedule's
        first stance where the old schedule had it then."""
        gait, at = self.switch
        self.switch = None
        where = {leg: self.target(leg, at) for leg in self.home}
        self._begin(self._switched(gait, at), {leg: t.position for leg, t in where.items()},
                    max(t.index for t in where.values()) + 1)

    def restart(self, t: float, feet: Mapping[str, np.ndarray], index: int) -> None:
        """Walk again from t (a halt ends; after a stand-up), every foot starting its first
        stance at `feet`, phase indices from `index` on."""
        self.halted_at = None
        self._begin(replace(self.params, start_time=t), feet, index)

    def _begin(self, params: GaitParams, feet: Mapping[str, np.ndarray], index: int) -> None:
        self._index_base = index
        self.params = params
        self.reset()
        for leg, p in feet.items():
            st = self._legs[leg]
            st['start'], st['position'] = np.array(p, float), np.array(p, float)

    def halt(self, t: float) -> None:
        """Stop the walk at t, for good: a foot in the air goes straight down to its foothold's
        height, every foot then stands where it is, and the torso is lowered by HALT_LOWER
        (the feet raised in base_link), each with a smooth start and end."""
        if self.halted_at is not None:
            return
        self.halted_at = t
        for st in self._legs.values():
            st['halt_from'] = st['position'].copy()
            st['halt_z'] = float(st['position'][2] if st['phase'] == STANCE
                                 else (st['end'] + st['shift'])[2])
            st['index'] += 1

    def _halted(self, leg: str, t: float) -> FootTarget:
        st = self._legs[leg]
        elapsed = max(0.0, t - self.halted_at)
        down = smoothstep(elapsed / HALT_SETTLE)
        lower = smoothstep((elapsed - HALT_SETTLE) / HALT_LOWER_TIME)
        pos = st['halt_from'].copy()
        pos[2] += (st['halt_z'] - pos[2]) * down + HALT_LOWER * lower
        rate = smoothstep_rate((elapsed - HALT_SETTLE) / HALT_LOWER_TIME) * HALT_LOWER / \
            HALT_LOWER_TIME
        duration = HALT_SETTLE + HALT_LOWER_TIME
        return FootTarget(STANCE, min(elapsed / duration, 1.0), self._index_base + st['index'],
                          duration, pos,
                          pos.copy(), np.array([0.0, 0.0, rate]), self.params.step_height,
                          0.0)

    def set_walk_plane(self, height: Optional[Callable[[float, float], float]]) -> None:
        """The ground's height z(x, y) in base_link (posture.plane_height of the walk plane)
        at which each swing starting from now ends; None: at the home height."""
        self._plane = height

    def move_feet(self, foot_velocity: Optional[Callable[[np.ndarray], np.ndarray]],
                  dt: float) -> None:
        """Move every stance foot, and every swing's foothold, by foot_velocity(p) * dt (the
        velocity in base_link of a point fixed in the world, posture.BodyTwist.foot_velocity);
        the targets' stance velocities include it from now on. None: no motion."""
        self._foot_velocity = foot_velocity
        if foot_velocity is None or dt <= 0:
            return
        for st in self._legs.values():
            if st['index'] < 0:
                continue
            point = st['position'] if st['phase'] == STANCE else st['end'] + st['shift']
            st['shift'] = st['shift'] + foot_velocity(point) * dt

    def set_body_velocity(self, vx: float, vy: float, wz: float) -> None:
        """Walk at (vx, vy) m/s and wz rad/s; refused (ValueError) when not finite or when a
        foot's stroke at it would exceed MAX_STROKE (the command is outside what this gait can
        step)."""
        if not all(math.isfinite(v) for v in (vx, vy, wz)):
            raise ValueError('body velocity must be finite')
        old, self.velocity = self.velocity, (vx, vy, wz)
        with np.errstate(over='ignore'):    # 1e308 m/s: an infinite stroke, refused below
            longest = max(float(np.linalg.norm(self._stroke_of(leg))) for leg in self.home)
        if longest > MAX_STROKE:
            self.velocity = old
            raise ValueError(f'body velocity ({vx:g}, {vy:g}, {wz:g}) needs a {longest:.3g} m '
                             f'stroke; at most {MAX_STROKE:g} m (stance {self.params.stance:g} '
                             's)')

    def _stroke_of(self, leg: str, params: Optional[GaitParams] = None) -> np.ndarray:
        vx, vy, wz = self.velocity
        h = self.home[leg]
        return np.array([vx - wz * h[1], vy + wz * h[0], 0.0]) * (params or self.params).stance

    def target(self, leg: str, t: float) -> FootTarget:
        """Nominal target of one leg at time t (t must not decrease between calls)."""
        if self.halted_at is not None:
            return self._halted(leg, t)
        if self.switch is not None and t >= self.switch[1] - 1e-9:     # (to rounding)
            self._do_switch()
        p = self.params
        ph = phase_of(p, leg, t)
        st = self._legs[leg]
        home = self.home[leg]
        if ph.index != st['index']:
            # a new phase starts where the previous one ended; a swing latches the command
            if st['index'] >= 0:
                st['start'] = st['end'] + st['shift'] if self._foot_velocity else st['end']
            st['shift'] = np.zeros(3)
            if ph.phase == SWING:
                st['stroke'] = self._stroke_of(leg)
                st['rise'] = self.swing_rise        # latched: a swing keeps its height
            st['index'] = ph.index
            v, _ = self._stance_velocity(st, p)
            if ph.phase == SWING:
                st['end'] = home + st['stroke'] / 2
                if self.footprint_yaw:
                    c, s_ = math.cos(self.footprint_yaw), math.sin(self.footprint_yaw)
                    x, y = st['end'][0], st['end'][1]
                    st['end'][0], st['end'][1] = c * x + s_ * y, -s_ * x + c * y
                if self._plane is not None:
                    st['end'][2] = self._plane(st['end'][0], st['end'][1])
                    if leg in self.reach:
                        st['end'] = _within(st['end'], *self.reach[leg])
            elif ph.index == 0:
                st['end'] = st['start'] + v * max(0.0, ph.duration - p.start_time)
            else:
                st['end'] = st['start'] + v * p.stance
        v, stroke_length = self._stance_velocity(st, p)
        moving = self._foot_velocity is not None     # the phase's end moved with the torso
        end = st['end'] + st['shift'] if moving else st['end']
        if ph.phase == STANCE:
            # eq. (5): p(t) = p0 + (S / T) t, here with S pointing backwards in base_link
            elapsed = (max(0.0, t - p.start_time) if ph.index == 0
                       else ph.progress * ph.duration)
            pos = st['start'] + v * elapsed
            if moving:
                pos = pos + st['shift']
        height = p.step_height + st['rise']         # (x + 0.0 is x: the paper's, bit for bit)
        if ph.phase == SWING:
            ctrl = swing_control_points(st['start'], end, height, v, p.swing_period)
            pos = bezier(ctrl, ph.progress)
        if leg in self.reach:           # (a target the leg would refuse: at the edge)
            pos = _within(pos, *self.reach[leg])
        v = v + self._foot_velocity(pos) if moving else v.copy()
        st['position'], st['phase'], st['target_end'] = pos, ph.phase, end
        return FootTarget(ph.phase, ph.progress, self._index_base + ph.index, ph.duration, pos,
                          end.copy(), v, height, stroke_length)

    def last_stance_positions(self) -> Dict[str, np.ndarray]:
        """Each leg's last target position (base_link) of the legs whose last target was a
        stance."""
        return {leg: st['position'] for leg, st in self._legs.items() if st['phase'] == STANCE}

    def last_swing_ends(self) -> Dict[str, Optional[np.ndarray]]:
        """Each leg's foothold (base_link) when its last target was a swing, else None."""
        return {leg: st.get('target_end') if st['phase'] == SWING else None
                for leg, st in self._legs.items()}

    @staticmethod
    def _stance_velocity(st: dict, p: GaitParams) -> Tuple[np.ndarray, float]:
        """A leg's stance velocity -S / T_stance (eq. 5) and its stroke's length |S|: once per
        stroke and gait (the same numbers as each tick's)."""
        c = st.get('velocity')
        if c is None or c[0] is not st['stroke'] or c[1] is not p:
            c = st['velocity'] = (st['stroke'], p, -st['stroke'] / p.stance,
                                  float(np.linalg.norm(st['stroke'])))
        return c[2], c[3]
