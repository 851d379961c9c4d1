"""Terrain scenes that compose with the robot model; pure Python, no MuJoCo.

A scene is a list of static boxes on a ground plane, and the height of the ground under the
robot's start. Scenes are named by a spec string, ``family`` or
``family:key=value,key=value`` (e.g. ``rough:seed=3,max_height=0.03``), so that a node
parameter or a config file can select one; each is reproducible from (family, parameters,
seed):

- ``flat``: the ground plane only.
- ``paper_blocks``: the paper's scenario (Sect. 4, Fig. 3): six 0.1 x 0.1 x 0.02 m blocks.
- ``blocks``: randomised blocks (count, size, height range, placement region, seed).
- ``rough``: a grid of cells with uniform random heights (seed).
- ``slope``: a ramp ahead of a flat run-in, ``direction`` up (0), down (1: the robot starts on
  a plateau) or across (2: the lane's left half tilts up sideways); with ``on=1`` the robot
  starts standing on it, parallel to it (up, down, or the whole lane tilted), and the seed
  changes the angle (x U(0.9, 1.1)) instead of moving the ramp. ``rough`` and ``blocks`` with
  ``on=1`` clear only the ground under each standing foot (FOOT_CLEARANCE), not the whole
  start footprint: the robot starts on them.
- ``stairs``: steps ahead of a flat run-in, ``direction`` up (0) or down (1: from a landing).

The two fixed families take a seed too: it moves their start on by up to ``jitter`` m, so
that seeds differ in where and when each foot meets an edge.

Every family but the paper's takes ``difficulty`` in [0, 1], mapped to its dimensions as
legged-robot terrain curricula do (obstacle height, slope angle, step rise grow with it; see
DIFFICULTY); a parameter given explicitly wins over the mapping. Nothing ever stands inside
the start footprint (the standing feet's bounding box grown by FOOTPRINT_MARGIN): random
boxes there are dropped, the fixed families start their obstacles beyond it, and a scene that
starts raised (a plateau, a landing) puts the robot on it (``start_height``).
"""
from __future__ import annotations

from dataclasses import dataclass, field
import inspect
import math
import random
from typing import Callable, Dict, List, Mapping, Optional, Tuple

Vec3 = Tuple[float, float, float]
FootXY = Mapping[str, Tuple[float, float]]

# Clearance around the standing feet (m): the foot sphere, the tibia capsule above it and
# room for the first, nominal footholds.
FOOTPRINT_MARGIN = 0.06
# Terrain starts this far ahead of the front feet (m) in the fixed families: a flat run-in.
RUN_IN = 0.08
# A slope the robot starts on (on=1) begins this far behind the start footprint (m).
ON_BEHIND = 0.05
# Rough cells and random blocks the robot starts on (on=1) keep this far off each standing
# foot's centre (m): the foot sphere (0.01) and a cell's worth of room to lift it.
FOOT_CLEARANCE = 0.03


@dataclass(frozen=True)
class Box:
    """A static box: centre position (m), half sizes (m), rotation about y then x (rad)."""

    name: str
    pos: Vec3
    half_size: Vec3
    pitch: float = 0.0
    roll: float = 0.0
    friction: float = 0.0     # sliding friction of its surface (0: the robot's feet's)

    def quat(self) -> Tuple[float, float, float, float]:
        """w x y z of R = Ry(pitch) Rx(roll)."""
        cp, sp = math.cos(self.pitch / 2), math.sin(self.pitch / 2)
        cr, sr = math.cos(self.roll / 2), math.sin(self.roll / 2)
        return (cp * cr, cp * sr, sp * cr, -sp * sr)


@dataclass(frozen=True)
class Scene:
    name: str
    boxes: List[Box] = field(default_factory=list)
    description: str = ''
    start_height: float = 0.0    # m: the terrain under the robot's start
    # rad: the terrain's tilt under the robot's start (it stands parallel to it): R = Ry Rx
    start_pitch: float = 0.0
    start_roll: float = 0.0
    # the boxes the robot starts on and that are no part of the family's feature (a plateau,
    # a landing): report.feature_share counts the feet on the others
    platforms: Tuple[str, ...] = ()


@dataclass(frozen=True)
class Footprint:
    """The start footprint: an axis-aligned rectangle in the ground plane (m)."""

    x0: float
    x1: float
    y0: float
    y1: float

    @classmethod
    def of(cls, foot_xy: FootXY, margin: float = FOOTPRINT_MARGIN) -> 'Footprint':
        xs = [p[0] for p in foot_xy.values()]
        ys = [p[1] for p in foot_xy.values()]
        return cls(min(xs) - margin, max(xs) + margin, min(ys) - margin, max(ys) + margin)

    def overlaps(self, box: Box) -> bool:
        """Conservative for rotated boxes: their bounding circle in the plane."""
        hx, hy = box.half_size[0], box.half_size[1]
        if box.pitch or box.roll:
            hx = hy = math.hypot(*box.half_size)
        x, y = box.pos[0], box.pos[1]
        return x + hx > self.x0 and x - hx < self.x1 and y + hy > self.y0 and y - hy < self.y1


# family -> {parameter: (value at difficulty 0, value at difficulty 1)}
DIFFICULTY: Dict[str, Dict[str, Tuple[float, float]]] = {
    'blocks': {'max_height': (0.01, 0.05), 'count': (10, 40)},
    'rough': {'max_height': (0.01, 0.05)},
    'slope': {'angle_deg': (3.0, 20.0)},
    'stairs': {'rise': (0.01, 0.05)},
    # the frontier (FRONTIER below): beyond what the paper's gait steps on
    'stones': {'size': (0.07, 0.035), 'gap': (0.01, 0.05)},
    'gaps': {'gap': (0.01, 0.06)},
    'obstacles': {'min_height': (0.02, 0.08), 'max_height': (0.04, 0.14)},
    'steep': {'angle_deg': (15.0, 35.0)},
    'ice': {'mu': (0.5, 0.05), 'cover': (0.3, 0.8)},
}
# The frontier families, scaled to this robot (robot.yaml; the paper's gait): a swing lifts a
# foot 0.06 m (step_height) and moves it 0.015 m (stroke) a step; the foot is a 0.01 m sphere;
# the torso's underside stands 0.106 m above the feet; the legs reach 0.122 m out from the TC
# joint. legged_gym's curriculum (terrain.py: stepping stones, gaps, pits, discrete obstacles,
# slopes) scaled so that difficulty 0 is within that and 1 beyond it:
# - stones: square stones on a lattice, 0.1 m above pits: stones 0.07 -> 0.035 m (3.5 foot
#   diameters), gaps 0.01 -> 0.05 m (a foot fits in from 0.02: it falls 0.1 m, above the
#   step height);
# - gaps: trenches 0.1 m deep across the lane every 0.12 m, 0.01 -> 0.06 m wide (a stride
#   is 0.015 m: a foot reaches every trench);
# - obstacles: 12 blocks 0.04-0.08 m wide, 0.02-0.04 m high at 0 to 0.08-0.14 m at 1 (the
#   step height 0.06 m is passed at difficulty 0.3; the torso's clearance at 0.8);
# - steep: the slope the robot stands on (on=1), 15 -> 35 deg (slope's own curriculum
#   stops at 20);
# - ice: low-friction patches 2 mm thick, mu 0.5 -> 0.05 (the feet's is 1.0), covering 30 ->
#   80 % of the lane.
FRONTIER = ('stones', 'gaps', 'obstacles', 'steep', 'ice')
PLATFORM_HEIGHT = 0.1        # m: the raised ground of stones and gaps (its pits' depth)
ICE_FLOOR = 0.002            # m: the floor of ice's cells (iced or not)


# Paper scene layout. The robot starts at the origin facing +x and walks along +x at
# stroke / T = 0.015 m/s (0.45 m in 30 s). Each block is centred on one foot's track (the y of
# its standing foot: front/rear +-0.101 m, middle +-0.202 m) with its leading edge at the x
# below, so that every leg meets a block at a different time within 30 s and the two middle
# legs (the paper's Fig. 5 leg) cross theirs between x = 0.10 and 0.30 m. Edges are relative to
# the foot's own start, listed as (track leg, leading-edge distance ahead of the foot). A rear
# leg's block ends before the front foot of its side (same track) stands.
PAPER_BLOCK_SIZE = (0.1, 0.1, 0.02)
PAPER_BLOCK_LAYOUT: Tuple[Tuple[str, float], ...] = (
    ('lf', 0.05), ('rf', 0.12), ('lm', 0.10), ('rm', 0.16), ('lr', 0.20), ('rr', 0.14),
)


def _paper_blocks(foot_xy: FootXY) -> Scene:
    sx, sy, sz = PAPER_BLOCK_SIZE
    boxes = []
    for i, (leg, ahead) in enumerate(PAPER_BLOCK_LAYOUT):
        x0, y0 = foot_xy[leg]
        boxes.append(Box(f'block{i}_{leg}', (x0 + ahead + sx / 2, y0, sz / 2),
                         (sx / 2, sy / 2, sz / 2)))
    return Scene('paper_blocks', boxes, 'six 0.1 x 0.1 x 0.02 m blocks, one on each foot track')


def _check(cond: bool, family: str, text: str) -> None:
    if not cond:
        raise ValueError(f'scene {family}: {text}')


def _blocks(foot_xy: FootXY, seed: int = 0, count: int = 20, size: float = 0.1,
            min_height: float = 0.005, max_height: float = 0.03, length: float = 0.45,
            width: float = 0.5, on: int = 0) -> Scene:
    # length: what a 30 s run covers at the paper's stroke (0.015 m/s); width: the feet's
    # tracks (|y| <= 0.2 m) and a little more
    _check(0 < min_height <= max_height <= 0.2, 'blocks', 'need 0 < min_height <= max_height '
           '<= 0.2')
    _check(0 < size <= 0.5 and length > 0 and width > 0, 'blocks',
           'size in (0, 0.5], length and width > 0')
    _check(0 <= count <= 200, 'blocks', 'count in [0, 200]')
    _check(int(on) in (0, 1), 'blocks', 'on must be 0 or 1')
    rng = random.Random(int(seed))
    clear = Footprint.of(foot_xy)
    free = _clear_of(foot_xy, int(on))
    x_from = clear.x0 if int(on) else clear.x1      # on: from the rear feet on
    boxes = []
    for k in range(int(round(count))):
        s = rng.uniform(0.5, 1.0) * size
        h = rng.uniform(min_height, max_height)
        x = rng.uniform(x_from - s, clear.x1 + length)
        y = rng.uniform(-width / 2, width / 2)
        box = Box(f'block_{k}', (x, y, h / 2), (s / 2, s / 2, h / 2))
        if free(box):
            boxes.append(box)
    return Scene('blocks', boxes, f'{len(boxes)} random blocks up to {size} m, heights '
                 f'[{min_height}, {max_height}] m, seed {seed}'
                 f'{"; around the standing feet" if int(on) else ""}')


def _clear_of(foot_xy: FootXY, on: int) -> Callable[[Box], bool]:
    """Whether a random box may stand: outside the start footprint, or with on=1 (the robot
    starts on the terrain) off every standing foot (within FOOT_CLEARANCE of it)."""
    if not on:
        clear = Footprint.of(foot_xy)
        return lambda box: not clear.overlaps(box)
    feet = [Footprint(x - FOOT_CLEARANCE, x + FOOT_CLEARANCE, y - FOOT_CLEARANCE,
                      y + FOOT_CLEARANCE) for x, y in foot_xy.values()]
    return lambda box: not any(f.overlaps(box) for f in feet)


def _rough(foot_xy: FootXY, seed: int = 0, max_height: float = 0.02,
           min_height: float = 0.0, cell: float = 0.05, x_start: float = -0.3,
           length: float = 1.2, width: float = 0.7, on: int = 0) -> Scene:
    _check(0 <= min_height <= max_height <= 0.2, 'rough', 'need 0 <= min_height <= '
           'max_height <= 0.2')
    _check(cell > 0 and length > 0 and width > 0, 'rough', 'cell, length and width must be > 0')
    _check(length / cell * width / cell <= 40000, 'rough', 'at most 40000 cells')
    _check(int(on) in (0, 1), 'rough', 'on must be 0 or 1')
    rng = random.Random(int(seed))
    free = _clear_of(foot_xy, int(on))
    nx, ny = int(round(length / cell)), int(round(width / cell))
    boxes = []
    for i in range(nx):
        for j in range(ny):
            h = rng.uniform(min_height, max_height)     # drawn for every cell: same seed, same
            if h <= 1e-4:                                # terrain whatever is cleared
                continue
            x = x_start + (i + 0.5) * cell
            y = -width / 2 + (j + 0.5) * cell
            box = Box(f'cell_{i}_{j}', (x, y, h / 2), (cell / 2, cell / 2, h / 2))
            if free(box):
                boxes.append(box)
    return Scene('rough', boxes, f'random cells of {cell} m, heights in [{min_height}, '
                 f'{max_height}] m, seed {seed}; '
                 f'{"the standing feet" if int(on) else "start footprint"} clear')


def _slab(name: str, x0: float, x1: float, z0: float, z1: float, width: float,
          t: float = 0.05) -> Box:
    """A slab whose top surface runs from (x0, z0) to (x1, z1), `width` wide, centred on y 0."""
    a = math.atan2(z1 - z0, x1 - x0)
    length = math.hypot(x1 - x0, z1 - z0)
    cx = (x0 + x1) / 2 + t * math.sin(a)
    cz = (z0 + z1) / 2 - t * math.cos(a)
    return Box(name, (cx, 0.0, cz), (length / 2, width / 2, t), -a)


def _start(clear: Footprint, family: str, start: Optional[float], seed: Optional[int],
           jitter: float) -> float:
    """Where a fixed family's terrain begins: after the run-in, moved on by U(0, jitter) m
    drawn from `seed` (so that seeds differ in where the feet meet the edges), or `start`."""
    if start is None:
        x0 = clear.x1 + RUN_IN
        if seed is not None:
            x0 += random.Random(int(seed)).uniform(0.0, jitter)
        return x0
    _check(start >= clear.x1, family, f'start must be beyond the start footprint '
           f'({clear.x1:.3f})')
    return start


def _slope(foot_xy: FootXY, angle_deg: float = 10.0, direction: int = 0, length: float = 1.0,
           width: float = 1.0, start: Optional[float] = None, seed: Optional[int] = None,
           jitter: float = 0.1, on: int = 0, angle_jitter: float = 0.1) -> Scene:
    _check(0 < angle_deg < 45, 'slope', 'angle_deg must be in (0, 45)')
    _check(int(direction) in (0, 1, 2), 'slope', 'direction must be 0 (up), 1 (down) or 2 '
           '(across)')
    _check(length > 0 and width > 0, 'slope', 'length and width must be > 0')
    _check(0 <= jitter <= 1, 'slope', 'jitter in [0, 1]')
    _check(int(on) in (0, 1), 'slope', 'on must be 0 (a run-in first) or 1 (start on it)')
    _check(0 <= angle_jitter < 1, 'slope', 'angle_jitter in [0, 1)')
    clear = Footprint.of(foot_xy)
    if int(on):
        return _slope_on(clear, angle_deg, int(direction), length, width, seed, angle_jitter)
    x0 = _start(clear, 'slope', start, seed, jitter)
    a = math.radians(angle_deg)
    rise = length * math.sin(a)
    run = length * math.cos(a)
    d = int(direction)
    if d == 0:
        boxes = [_slab('ramp', x0, x0 + run, 0.0, rise, width)]
        return Scene('slope', boxes, f'{angle_deg:g} deg up, from {x0:.2f} m')
    if d == 1:
        back = clear.x0 - 0.3
        boxes = [_slab('plateau', back, x0, rise, rise, width),
                 _slab('ramp', x0, x0 + run, rise, 0.0, width)]
        return Scene('slope', boxes, f'{angle_deg:g} deg down from a {rise:.3f} m plateau, '
                     f'from {x0:.2f} m', start_height=rise, platforms=('plateau',))
    # across: beyond the run-in, the lane's left half (y > 0) rises at angle_deg to the left
    t = 0.05
    half = width / 2
    box = Box('side_slope', (x0 + run / 2, half / 2 * math.cos(a) + t * math.sin(a),
                             half / 2 * math.sin(a) - t * math.cos(a)),
              (run / 2, half / 2, t), 0.0, a)
    return Scene('slope', [box], f'{angle_deg:g} deg side slope (left half of the lane), from '
                 f'{x0:.2f} m')


def _slope_on(clear: Footprint, angle_deg: float, direction: int, length: float,
              width: float, seed: Optional[int], angle_jitter: float) -> Scene:
    """The robot standing on the slope from the start, parallel to it (the whole window on
    the feature): a ramp from ON_BEHIND m behind the start footprint, up or down along +x, or
    the whole lane tilted sideways (left up). The seed changes the terrain itself: the angle
    is angle_deg x U(1 - angle_jitter, 1 + angle_jitter)."""
    if seed is not None:
        angle_deg *= random.Random(int(seed)).uniform(1 - angle_jitter, 1 + angle_jitter)
    _check(angle_deg < 45, 'slope', f'angle_deg with its jitter must stay below 45 (the seed '
           f'drew {angle_deg:.3g})')
    a = math.radians(angle_deg)
    xb, run, rise = clear.x0 - ON_BEHIND, length * math.cos(a), length * math.sin(a)
    _check(xb + run > clear.x1 + 0.3, 'slope', f'length must reach 0.3 m past the start '
           f'footprint ({clear.x1 - xb + 0.3:.2f} m of run at least)')
    if direction == 2:
        half = width / 2
        z0 = half * math.tan(a)         # the lane's right edge at the ground
        t = 0.05
        box = Box('side_slope', (xb + run / 2, t * math.sin(a), z0 - t * math.cos(a)),
                  (run / 2, half / math.cos(a), t), 0.0, a)
        return Scene('slope', [box], f'{angle_deg:.3g} deg side slope under the start (left '
                     'up)', start_height=z0, start_roll=a)
    up = direction == 0
    z_start, z_end = (0.0, rise) if up else (rise, 0.0)
    ramp = _slab('ramp', xb, xb + run, z_start, z_end, width)
    under = z_start + (z_end - z_start) * (0.0 - xb) / run     # the ramp's top at x = 0
    kind = 'up' if up else 'down'
    return Scene('slope', [ramp], f'{angle_deg:.3g} deg {kind}, standing on it from the start',
                 start_height=under, start_pitch=-a if up else a)


def _stairs(foot_xy: FootXY, rise: float = 0.03, tread: float = 0.15, steps: int = 4,
            direction: int = 0, width: float = 1.0, start: Optional[float] = None,
            seed: Optional[int] = None, jitter: float = 0.1) -> Scene:
    _check(0 < rise <= 0.1, 'stairs', 'rise must be in (0, 0.1]')
    _check(tread >= 0.05 and width > 0, 'stairs', 'tread >= 0.05 and width > 0')
    _check(1 <= steps <= 50, 'stairs', 'steps in [1, 50]')
    _check(int(direction) in (0, 1), 'stairs', 'direction must be 0 (up) or 1 (down)')
    _check(0 <= jitter <= 1, 'stairs', 'jitter in [0, 1]')
    clear = Footprint.of(foot_xy)
    x0 = _start(clear, 'stairs', start, seed, jitter)
    n = int(round(steps))
    up = int(direction) == 0
    boxes = []
    for k in range(n):
        if up:      # n steps, the last one a landing three treads long
            xa = x0 + k * tread
            xb = xa + (3 * tread if k == n - 1 else tread)
            h = (k + 1) * rise
        else:       # the landing the robot starts on, then n - 1 steps down to the ground
            xa = clear.x0 - 0.3 if k == 0 else x0 + (k - 1) * tread
            xb = x0 + k * tread
            h = (n - k) * rise
        boxes.append(Box(f'step_{k}', ((xa + xb) / 2, 0.0, h / 2),
                         ((xb - xa) / 2, width / 2, h / 2)))
    kind = 'up' if up else 'down from a landing'
    return Scene('stairs', boxes, f'{n} steps {kind}, rise {rise} m, tread {tread} m, from '
                 f'{x0:.2f} m', start_height=0.0 if up else n * rise,
                 platforms=() if up else ('step_0',))


def _start_pad(clear: Footprint, height: float, x1: float, width: float) -> Box:
    """The solid ground the robot starts on at `height`: from behind the start footprint to
    x1 (just past the front feet), `width` wide."""
    x0 = clear.x0 - 0.05
    return Box('start_pad', ((x0 + x1) / 2, 0.0, height / 2),
               ((x1 - x0) / 2, width / 2, height / 2))


def _front(foot_xy: FootXY) -> float:
    """Just past the front feet (m): where a frontier feature begins (the front feet on it
    in their first step)."""
    return max(p[0] for p in foot_xy.values()) + 0.02


def _stones(foot_xy: FootXY, size: float = 0.05, gap: float = 0.03, length: float = 0.6,
            width: float = 0.6, seed: int = 0, jitter: float = 0.005) -> Scene:
    _check(0.02 <= size <= 0.3 and 0 <= gap <= 0.2, 'stones', 'size in [0.02, 0.3], gap in '
           '[0, 0.2]')
    _check(length > 0 and width > 0 and 0 <= jitter <= gap / 2 + 1e-12, 'stones',
           'length, width > 0 and jitter in [0, gap / 2]')
    rng = random.Random(int(seed))
    clear, x1, h = Footprint.of(foot_xy), _front(foot_xy), PLATFORM_HEIGHT
    boxes = [_start_pad(clear, h, x1, width)]
    pitch = size + gap
    for i in range(int(length / pitch)):
        for j in range(int(width / pitch)):
            x = x1 + gap + (i + 0.5) * pitch - gap / 2 + rng.uniform(-jitter, jitter)
            y = -width / 2 + (j + 0.5) * pitch + rng.uniform(-jitter, jitter)
            boxes.append(Box(f'stone_{i}_{j}', (x, y, h / 2), (size / 2, size / 2, h / 2)))
    return Scene('stones', boxes, f'stones of {size:.3g} m, gaps {gap:.3g} m, {h} m above '
                 f'pits, from {x1:.2f} m, seed {seed}', start_height=h,
                 platforms=('start_pad',))


def _gaps(foot_xy: FootXY, gap: float = 0.03, spacing: float = 0.12, length: float = 0.6,
          width: float = 0.8, seed: int = 0, jitter: float = 0.02) -> Scene:
    _check(0 <= gap < spacing and spacing > 0, 'gaps', 'need 0 <= gap < spacing')
    _check(length > 0 and width > 0 and 0 <= jitter < spacing - gap, 'gaps',
           'length, width > 0, jitter in [0, spacing - gap)')
    rng = random.Random(int(seed))
    clear, x, h = Footprint.of(foot_xy), _front(foot_xy), PLATFORM_HEIGHT
    boxes = [_start_pad(clear, h, x, width)]
    end = x + length
    k = 0
    while x < end:
        run = spacing - gap + rng.uniform(-jitter, jitter)      # ground, then a trench
        boxes.append(Box(f'ground_{k}', (x + gap + run / 2, 0.0, h / 2),
                         (run / 2, width / 2, h / 2)))
        x += gap + run
        k += 1
    return Scene('gaps', boxes, f'trenches {gap:.3g} m wide and {h} m deep every about '
                 f'{spacing} m, seed {seed}', start_height=h, platforms=('start_pad',))


def _obstacles(foot_xy: FootXY, min_height: float = 0.04, max_height: float = 0.08,
               count: int = 12, seed: int = 0, length: float = 0.45,
               width: float = 0.5) -> Scene:
    """Blocks taller than the paper's: `blocks` with its own curriculum (min to max height),
    0.04-0.08 m wide."""
    scene = _blocks(foot_xy, seed, count, 0.08, min_height, max_height, length, width)
    text = scene.description.replace('random blocks', 'obstacles')
    return Scene('obstacles', scene.boxes, text)


def _steep(foot_xy: FootXY, angle_deg: float = 25.0, direction: int = 0, seed: int = 0,
           angle_jitter: float = 0.05) -> Scene:
    """The slope the robot stands on (slope on=1) beyond the slope family's 20 deg."""
    _check(0 < angle_deg < 45, 'steep', 'angle_deg must be in (0, 45)')
    _check(int(direction) in (0, 1, 2), 'steep', 'direction must be 0, 1 or 2')
    scene = _slope_on(Footprint.of(foot_xy), angle_deg, int(direction), 1.3, 1.0, seed,
                      angle_jitter)
    return Scene('steep', scene.boxes, scene.description, scene.start_height,
                 scene.start_pitch, scene.start_roll)


def _ice(foot_xy: FootXY, mu: float = 0.2, cover: float = 0.5, patch: float = 0.12,
         length: float = 0.6, width: float = 0.6, seed: int = 0) -> Scene:
    """A floor ICE_FLOOR thick of `patch` m cells from behind the start footprint on, each
    cell iced (sliding friction mu) with probability `cover`, the others of the feet's own
    friction; the robot starts on it (the cells under its feet may be iced)."""
    _check(0.01 <= mu <= 2 and 0 <= cover <= 1 and 0.02 <= patch <= 1, 'ice',
           'mu in [0.01, 2], cover in [0, 1], patch in [0.02, 1]')
    _check(length > 0 and width > 0, 'ice', 'length and width must be > 0')
    rng = random.Random(int(seed))
    clear, t = Footprint.of(foot_xy), ICE_FLOOR / 2
    boxes, dry = [], []
    for i in range(int(math.ceil((length + clear.x1 - clear.x0 + 0.1) / patch))):
        for j in range(int(math.ceil(width / patch))):
            iced = rng.random() < cover
            name = f'{"ice" if iced else "floor"}_{i}_{j}'
            boxes.append(Box(name, (clear.x0 - 0.05 + (i + 0.5) * patch,
                                    -width / 2 + (j + 0.5) * patch, t), (patch / 2, patch / 2, t),
                             friction=mu if iced else 0.0))
            dry += [] if iced else [name]
    return Scene('ice', boxes, f'ice patches of {patch} m, mu {mu:.3g}, cover {cover:.2g}, '
                 f'seed {seed}', start_height=ICE_FLOOR, platforms=tuple(dry))


def _flat(foot_xy: FootXY) -> Scene:
    return Scene('flat', [], 'ground plane only')


SceneFactory = Callable[..., Scene]
SCENES: Dict[str, SceneFactory] = {
    'flat': _flat, 'paper_blocks': _paper_blocks, 'blocks': _blocks, 'rough': _rough,
    'slope': _slope, 'stairs': _stairs, 'stones': _stones, 'gaps': _gaps,
    'obstacles': _obstacles, 'steep': _steep, 'ice': _ice,
}
INTEGER_PARAMETERS = ('seed', 'count', 'steps', 'direction', 'on')


def scene_parameters(family: str) -> List[str]:
    """The parameters a family takes (difficulty included where DIFFICULTY maps it)."""
    names = [p for p in inspect.signature(SCENES[family]).parameters if p != 'foot_xy']
    return names + (['difficulty'] if family in DIFFICULTY else [])


def parse_scene_spec(spec: str) -> Tuple[str, Dict[str, float]]:
    """'rough:seed=3,max_height=0.03' -> ('rough', {'seed': 3.0, 'max_height': 0.03}).
    Unknown families and parameters are refused by name, with the known ones."""
    name, _, rest = spec.strip().partition(':')
    if name not in SCENES:
        raise ValueError(f'unknown scene {name!r}; scenes are {", ".join(SCENES)}')
    known = scene_parameters(name)
    params: Dict[str, float] = {}
    for item in filter(None, (s.strip() for s in rest.split(','))):
        key, eq, value = item.partition('=')
        key = key.strip()
        if not eq:
            raise ValueError(f'scene {name}: parameter {item!r} is not key=value')
        if key not in known:
            raise ValueError(f'scene {name}: unknown parameter {key!r}; known: '
                             f'{", ".join(known) or "none"}')
        if key in INTEGER_PARAMETERS:       # exact: a seed above 2^53 is no float
            try:
                params[key] = int(value.strip())
            except ValueError:
                raise ValueError(f'scene {name}: {key} must be an integer, got '
                                 f'{value.strip()!r}') from None
            continue
        try:
            params[key] = float(value)
        except ValueError:
            raise ValueError(f'scene {name}: {key} must be a number') from None
        if not math.isfinite(params[key]):
            raise ValueError(f'scene {name}: {key} must be finite')
    d = params.pop('difficulty', None)
    if d is not None:
        if not 0 <= d <= 1:
            raise ValueError(f'scene {name}: difficulty must be in [0, 1], got {d:g}')
        for key, (lo, hi) in DIFFICULTY[name].items():
            params.setdefault(key, lo + (hi - lo) * d)
    return name, params


def split_difficulty(spec: str) -> Tuple[str, Optional[float]]:
    """'rough:seed=3,difficulty=0.5' -> ('rough:seed=3', 0.5): the terrain without its
    difficulty, and the difficulty (None when the spec gives none). The spec is validated."""
    parse_scene_spec(spec)
    name, _, rest = spec.strip().partition(':')
    items = [s.strip() for s in rest.split(',') if s.strip()]
    d = [float(i.partition('=')[2]) for i in items if i.partition('=')[0].strip() ==
         'difficulty']
    others = [i for i in items if i.partition('=')[0].strip() != 'difficulty']
    return name + (':' + ','.join(others) if others else ''), (d[-1] if d else None)


def make_scene(spec: str, foot_xy: FootXY) -> Scene:
    """Build a scene from its spec; foot_xy: standing foot positions (x, y) per leg."""
    name, params = parse_scene_spec(spec)
    for key in INTEGER_PARAMETERS:          # a difficulty's mapping gives a count as a float
        if key in params:
            params[key] = int(round(params[key]))
    return SCENES[name](foot_xy, **params)
