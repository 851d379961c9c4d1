"""One /tf message per tick from the tick's joint positions and body pose; no ROS.

A driver publishes /joint_states and /body/pose with the same stamp every tick (the robot
interface). The body pose gives world -> base_link (the pose's own frame -> the URDF's root),
the joints every moving joint's transform (hexapod_description.robot_state). The two are paired
by stamp, so that each tick is one message holding the whole tree, and a recorder can count it
as one message of the tick. Without a body pose (a robot with no motion capture) the joints
alone are published on every /joint_states.
"""
from __future__ import annotations

from dataclasses import dataclass
import math
from typing import List, Optional, Sequence, Tuple

import numpy as np

from hexapod_description.robot_state import RobotStateModel, Transform


@dataclass
class TickTransforms:
    """The transforms of one tick, stamped (ns)."""

    stamp: int
    transforms: List[Transform]


def body_transform(frame: str, child: str, position: Sequence[float],
                   quat_wxyz: Sequence[float]) -> Transform:
    """world -> base_link from a body pose; ValueError on a non-finite value or a rotation
    that is not a unit quaternion (within 1e-3)."""
    p = np.asarray(position, dtype=float)
    q = np.asarray(quat_wxyz, dtype=float)
    if p.shape != (3,) or q.shape != (4,) or not (np.all(np.isfinite(p))
                                                  and np.all(np.isfinite(q))):
        raise ValueError('body pose is not finite')
    norm = math.sqrt(float(q @ q))
    if abs(norm - 1.0) > 1e-3:
        raise ValueError(f'body orientation is not a unit quaternion (norm {norm:g})')
    return Transform(frame or 'world', child, p, q / norm)


class StatePairing:
    """Pairs each tick's joint positions and body pose (by stamp) into one TickTransforms.

    A tick's joints wait for its pose and the other way round; a newer stamp replaces what
    waited (that tick is then incomplete and counted in `dropped`)."""

    def __init__(self, model: RobotStateModel, body_pose: bool = True) -> None:
        self.model, self.body_pose = model, body_pose
        self._joints: Optional[Tuple[int, List[Transform]]] = None
        self._pose: Optional[Tuple[int, Transform]] = None
        self.dropped = 0

    def on_joints(self, stamp: int, names: Sequence[str], positions: Sequence[float]
                  ) -> Optional[TickTransforms]:
        if len(names) != len(positions):
            raise ValueError(f'{len(names)} joint names but {len(positions)} positions')
        joints = self.model.transforms(dict(zip(names, positions)))
        if not self.body_pose:
            return TickTransforms(stamp, joints)
        if self._joints is not None:
            self.dropped += 1
        self._joints = (stamp, joints)
        return self._pair()

    def on_pose(self, stamp: int, body: Transform) -> Optional[TickTransforms]:
        if not self.body_pose:
            return None
        if self._pose is not None:
            self.dropped += 1
        self._pose = (stamp, body)
        return self._pair()

    def _pair(self) -> Optional[TickTransforms]:
        if self._joints is None or self._pose is None:
            return None
        (tj, joints), (tp, body) = self._joints, self._pose
        if tj != tp:
            # the older one will never be completed
            if tj < tp:
                self._joints = None
            else:
                self._pose = None
            self.dropped += 1
            return None
        self._joints = self._pose = None
        return TickTransforms(tj, [body] + joints)
