"""Terrain scenes that compose with the robot model; pure Python, no MuJoCo.

A scene is a list of static boxes on a ground plane. Scenes are named by a spec string,
``name`` or ``name:key=value,key=value`` (e.g. ``rough:seed=3,max_height=0.03``), so that a
node parameter or a config file can select one:

- ``flat``: the ground plane only.
- ``paper_blocks``: the paper's scenario (Sect. 4, Fig. 3): six 0.1 x 0.1 x 0.02 m blocks.
- ``rough``: random blocks from a seed (a grid of cells with uniform random heights).
- ``slope``: a ramp of a given angle ahead of the robot (the paper's future work).
"""
from __future__ import annotations

from dataclasses import dataclass, field
import math
import random
from typing import Callable, Dict, List, Mapping, Tuple

Vec3 = Tuple[float, float, float]


@dataclass(frozen=True)
class Box:
    """A static box: centre position (m), half sizes (m), rotation about y (rad)."""

    name: str
    pos: Vec3
    half_size: Vec3
    pitch: float = 0.0


@dataclass(frozen=True)
class Scene:
    name: str
    boxes: List[Box] = field(default_factory=list)
    description: str = ''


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


def _paper_blocks(foot_xy: Mapping[str, Tuple[float, float]]) -> Scene:
    sx, sy, sz = PAPER_BLOCK_SIZE
    boxes = []
    for i, (leg, ahead) in enumerate(PAPER_BLOCK_LAYOUT):
        x0, y0 = foot_xy[leg]
        boxes.append(Box(f'block{i}_{leg}', (x0 + ahead + sx / 2, y0, sz / 2),
                         (sx / 2, sy / 2, sz / 2)))
    return Scene('paper_blocks', boxes, 'six 0.1 x 0.1 x 0.02 m blocks, one on each foot track')


def _rough(seed: int = 0, max_height: float = 0.02, min_height: float = 0.0,
           cell: float = 0.05, x_start: float = -0.3, length: float = 1.2,
           width: float = 0.7) -> Scene:
    if not (0 <= min_height <= max_height):
        raise ValueError('rough: need 0 <= min_height <= max_height')
    if cell <= 0 or length <= 0 or width <= 0:
        raise ValueError('rough: cell, length and width must be > 0')
    rng = random.Random(int(seed))
    nx, ny = int(round(length / cell)), int(round(width / cell))
    boxes = []
    for i in range(nx):
        for j in range(ny):
            h = rng.uniform(min_height, max_height)
            if h <= 1e-4:
                continue
            x = x_start + (i + 0.5) * cell
            y = -width / 2 + (j + 0.5) * cell
            boxes.append(Box(f'cell_{i}_{j}', (x, y, h / 2), (cell / 2, cell / 2, h / 2)))
    return Scene('rough', boxes, f'random cells of {cell} m, heights in [{min_height}, '
                 f'{max_height}] m, seed {seed}')


def _slope(angle_deg: float = 10.0, start: float = 0.3, length: float = 1.0,
           width: float = 1.0) -> Scene:
    if not 0 < angle_deg < 45:
        raise ValueError('slope: angle_deg must be in (0, 45)')
    a = math.radians(angle_deg)
    t = 0.05  # ramp slab half thickness
    # a slab rotated by -a about y whose top surface passes through (start, 0, 0)
    cx = start + length / 2 * math.cos(a) + t * math.sin(a)
    cz = length / 2 * math.sin(a) - t * math.cos(a)
    return Scene('slope', [Box('ramp', (cx, 0.0, cz), (length / 2, width / 2, t), -a)],
                 f'ramp of {angle_deg} deg starting {start} m ahead')


def _flat() -> Scene:
    return Scene('flat', [], 'ground plane only')


SceneFactory = Callable[..., Scene]
SCENES: Dict[str, SceneFactory] = {
    'flat': _flat, 'paper_blocks': _paper_blocks, 'rough': _rough, 'slope': _slope,
}


def parse_scene_spec(spec: str) -> Tuple[str, Dict[str, float]]:
    """'rough:seed=3,max_height=0.03' -> ('rough', {'seed': 3.0, 'max_height': 0.03})."""
    name, _, rest = spec.strip().partition(':')
    if name not in SCENES:
        raise ValueError(f'unknown scene {name!r}; scenes are {", ".join(SCENES)}')
    params: Dict[str, float] = {}
    for item in filter(None, (s.strip() for s in rest.split(','))):
        key, eq, value = item.partition('=')
        if not eq:
            raise ValueError(f'scene {name}: parameter {item!r} is not key=value')
        try:
            params[key.strip()] = float(value)
        except ValueError:
            raise ValueError(f'scene {name}: {key.strip()} must be a number') from None
        if not math.isfinite(params[key.strip()]):
            raise ValueError(f'scene {name}: {key.strip()} must be finite')
    return name, params


def make_scene(spec: str, foot_xy: Mapping[str, Tuple[float, float]]) -> Scene:
    """Build a scene from its spec; foot_xy: standing foot positions (x, y) per leg."""
    name, params = parse_scene_spec(spec)
    factory = SCENES[name]
    try:
        if name == 'paper_blocks':
            if params:
                raise TypeError('paper_blocks takes no parameters')
            return factory(foot_xy)
        return factory(**params)
    except TypeError as e:
        raise ValueError(f'scene {name}: {e}') from None
