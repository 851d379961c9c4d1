"""The terrain's height under any point, from a scene's boxes; numpy only, no MuJoCo, no ROS.

A scene (hexapod_description.scenes) is a ground plane at z = 0 and static boxes, each at a
centre c with half sizes h and a rotation R = Ry(pitch) Rx(roll). The terrain's height at
(x, y) is the highest point on the vertical line through (x, y) that is inside some box, or
0 (the plane). In a box's frame the line is q(z) = R^T ((x, y, 0) - c) + z R^T e_z, inside the
box where |q_i(z)| <= h_i for i = x, y, z: three intervals of z (the slab method of ray-box
intersection, Kay and Kajiya 1986), whose intersection, when not empty, ends at the box's
top along that line. This is what MuJoCo's ray test finds for the same scene
(test_falls.py checks it against mujoco.mj_ray), without a model or a simulation: the
measures of a bag need only its config.
"""
from __future__ import annotations

from dataclasses import dataclass
import functools
from typing import Any, Dict, Mapping, Optional, Sequence

import numpy as np

# points at a time against every box (memory: points x boxes x 3 floats)
_CHUNK = 1024


@dataclass(frozen=True)
class Terrain:
    """A scene's height field: boxes as arrays (centres (B, 3), half sizes (B, 3), rotations
    (B, 3, 3) box -> world) over the ground plane z = 0."""

    centres: np.ndarray
    half_sizes: np.ndarray
    rotations: np.ndarray
    name: str = ''

    @classmethod
    def of_boxes(cls, boxes: Sequence[Any], name: str = '') -> 'Terrain':
        """From hexapod_description.scenes.Box-like objects (pos, half_size, quat())."""
        centres = np.array([b.pos for b in boxes], float).reshape(-1, 3)
        half = np.array([b.half_size for b in boxes], float).reshape(-1, 3)
        rots = rotation_matrices(np.array([b.quat() for b in boxes], float).reshape(-1, 4))
        return cls(centres, half, rots, name)

    @classmethod
    def flat(cls) -> 'Terrain':
        return cls.of_boxes([], 'flat')

    def covers(self, xy: np.ndarray) -> np.ndarray:
        """Whether each point of xy (..., 2|3) is over some box (a top above the plane)."""
        return self.height(xy) > 1e-9

    def height(self, xy: np.ndarray) -> np.ndarray:
        """The terrain's height (m) under each point of xy (..., 2) (or (..., 3): z ignored)."""
        p = np.asarray(xy, float)
        if p.shape[-1] not in (2, 3):
            raise ValueError(f'terrain height: points must be (..., 2) or (..., 3), got '
                             f'{p.shape}')
        flat = p[..., :2].reshape(-1, 2)
        out = np.zeros(len(flat))
        if len(self.centres):
            for k in range(0, len(flat), _CHUNK):
                out[k:k + _CHUNK] = self._tops(flat[k:k + _CHUNK])
        return out.reshape(p.shape[:-1])

    def inclination(self, xy: np.ndarray) -> np.ndarray:
        """The terrain's inclination (rad) under each point of xy (..., 2|3): the angle
        between the world's z axis and the normal of the surface that is the terrain's top
        there (a tilted box's top face: a ramp's slope; 0 on the plane and on level boxes)."""
        p = np.asarray(xy, float)
        flat = p[..., :2].reshape(-1, 2)
        out = np.zeros(len(flat))
        tilted = np.flatnonzero(~self._level) if len(self.centres) else []
        if len(tilted) and len(flat):
            top = self.height(flat)
            for b in tilted:
                one = np.zeros(len(self.centres), bool)
                one[b] = True
                mine = self._slab_tops(flat, one)
                here = (mine > 0) & (np.abs(mine - top) < 1e-9)
                out[here] = np.arccos(np.clip(self.rotations[b, 2, 2], -1.0, 1.0))
        return out.reshape(p.shape[:-1])

    def _tops(self, xy: np.ndarray) -> np.ndarray:
        """max(0, the highest box top over each point (N, 2)): the slab method per box; an
        unrotated box's is its top face over its footprint (the same, at a tenth the cost)."""
        near = self._near(xy)
        out = np.zeros(len(xy))
        level = near & self._level
        if level.any():
            c, h = self.centres[level], self.half_sizes[level]
            over = np.all(np.abs(xy[:, None, :] - c[None, :, :2]) <= h[None, :, :2], axis=2)
            out = np.maximum(out, np.where(over, (c[:, 2] + h[:, 2])[None], 0.0).max(axis=1))
        tilted = near & ~self._level
        if tilted.any():
            out = np.maximum(out, self._slab_tops(xy, tilted))
        return out

    @functools.cached_property
    def _level(self) -> np.ndarray:
        """The boxes whose rotation is the identity."""
        return np.all(np.abs(self.rotations - np.eye(3)) < 1e-12, axis=(1, 2))

    def _slab_tops(self, xy: np.ndarray, boxes: np.ndarray) -> np.ndarray:
        """The highest top of the chosen (rotated) boxes over each point, or 0."""
        c, h, r = self.centres[boxes], self.half_sizes[boxes], self.rotations[boxes]
        base = np.concatenate([xy, np.zeros((len(xy), 1))], axis=1)
        q0 = np.einsum('bji,nbj->nbi', r, base[:, None, :] - c[None])   # R^T (p0 - c)
        dz = r[:, 2, :]                                                  # R^T e_z, (B, 3)
        with np.errstate(divide='ignore', invalid='ignore'):
            a = (-h[None] - q0) / dz[None]
            b = (h[None] - q0) / dz[None]
        lo, hi = np.minimum(a, b), np.maximum(a, b)
        parallel = np.abs(dz)[None] < 1e-12      # the line parallel to a face pair: inside
        inside = np.abs(q0) <= h[None]           # the slab whatever z, or never
        lo = np.where(parallel, np.where(inside, -np.inf, np.inf), lo)
        hi = np.where(parallel, np.where(inside, np.inf, -np.inf), hi)
        top, bottom = hi.min(axis=2), lo.max(axis=2)
        top = np.where(top >= bottom, top, -np.inf)
        return np.maximum(top.max(axis=1), 0.0)

    def _near(self, xy: np.ndarray) -> np.ndarray:
        """The boxes whose bounding circle in the plane reaches the points' bounding box."""
        reach = np.linalg.norm(self.half_sizes, axis=1)
        lo, hi = xy.min(axis=0), xy.max(axis=0)
        c = self.centres[:, :2]
        return np.all((c + reach[:, None] >= lo) & (c - reach[:, None] <= hi), axis=1)


def rotation_matrices(q: np.ndarray) -> np.ndarray:
    """The rotation matrices (..., 3, 3) of unit quaternions (..., 4), w x y z."""
    q = np.asarray(q, float)
    w, x, y, z = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    return np.stack([
        np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], -1),
        np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], -1),
        np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], -1)],
        -2)


def terrain_of(config: Mapping[str, Any], features: bool = False) -> Optional[Terrain]:
    """The terrain a run's experiment config simulated (its scene spec with its seed, as the
    bridge builds it); None when the config names no scene this can build (an MJCF file).
    features: only the family's feature, without the boxes the robot starts on (a plateau, a
    landing: scenes.Scene.platforms)."""
    from hexapod_description.robot import LEGS, load_robot
    from hexapod_description.scenes import make_scene
    from hexapod_experiment.experiment import parse_experiment
    d: Dict[str, Any] = dict(config)
    if not d.get('name'):
        return None
    spec = parse_experiment(d).scene_spec()
    if spec.endswith('.xml'):
        return None
    robot = load_robot()
    scene = make_scene(spec, {leg: tuple(robot.standing_foot(leg)[:2]) for leg in LEGS})
    boxes = [b for b in scene.boxes if b.name not in scene.platforms] if features \
        else scene.boxes
    return Terrain.of_boxes(boxes, spec)
