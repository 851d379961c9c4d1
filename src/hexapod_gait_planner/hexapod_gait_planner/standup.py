"""Standing up and sitting down (beyond the paper); no ROS.

A transition is a sequence of straight foot moves of all six legs at once, in base_link, each
with a smoothstep profile p(t) = a + (b - a) s(u), s(u) = 3u^2 - 2u^3, u = (t - t0) / T, whose
duration T is the shortest at which no joint exceeds max_joint_speed: with q(s) the IK along
the move and |ds/du| <= 3/2,

    T = 3/2 max_s |dq/ds| / max_joint_speed                                     (S1)

(|dq/ds| by finite differences over the move, every joint of every leg). Standing up from
lying (or from wherever the feet are): first the feet placed over their standing footholds at
their current height (the torso stays down), then the feet pushed down to the standing height
(the torso raised). Sitting down is the reverse: the torso lowered onto the ground (the feet
raised to the lying height), feet where they are. The mode machine (StandSit) says which
moves are allowed when: a stand-up only from lying, a sit-down only while standing or walking.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Mapping, Optional, Sequence, Tuple

from hexapod_description.kinematics import LegKinematics
from hexapod_description.robot import LEGS
import numpy as np

from .gait import smoothstep, smoothstep_rate

LYING, STANDING_UP, WALKING, SITTING_DOWN = 'lying', 'standing up', 'walking', 'sitting down'


@dataclass(frozen=True)
class Move:
    start: np.ndarray       # (6, 3) feet, LEGS order
    end: np.ndarray
    t0: float
    duration: float

    def at(self, t: float) -> Tuple[np.ndarray, np.ndarray]:
        """Feet positions (6, 3) and velocities (6, 3) at t."""
        if self.duration <= 0:
            return self.end.copy(), np.zeros_like(self.end)
        u = (t - self.t0) / self.duration
        return (self.start + (self.end - self.start) * smoothstep(u),
                (self.end - self.start) * (smoothstep_rate(u) / self.duration))


def move_duration(kin: Mapping[str, LegKinematics], start: np.ndarray, end: np.ndarray,
                  max_joint_speed: float, samples: int = 40) -> float:
    """(S1): the shortest duration of the move start -> end at max_joint_speed (rad/s)."""
    if not max_joint_speed > 0:
        raise ValueError('max_joint_speed must be > 0')
    s = np.linspace(0.0, 1.0, samples + 1)
    worst = 0.0
    for k, leg in enumerate(LEGS):
        q = np.array([kin[leg].ik(start[k] + (end[k] - start[k]) * v).angles for v in s])
        worst = max(worst, float(np.abs(np.diff(q, axis=0)).max()) * samples)
    return 1.5 * worst / max_joint_speed


class Transition:
    """Moves one after the other, from t0."""

    def __init__(self, kin: Mapping[str, LegKinematics], waypoints: Sequence[np.ndarray],
                 t0: float, max_joint_speed: float) -> None:
        self.moves = []
        t = t0
        for a, b in zip(waypoints, waypoints[1:]):
            d = move_duration(kin, a, b, max_joint_speed)
            self.moves.append(Move(np.asarray(a, float), np.asarray(b, float), t, d))
            t += d
        self.end_time = t

    def at(self, t: float) -> Tuple[np.ndarray, np.ndarray]:
        for m in self.moves:
            if t <= m.t0 + m.duration:
                return m.at(t)
        return self.moves[-1].at(t)


def stand_up_waypoints(feet: np.ndarray, standing: np.ndarray) -> list:
    """Feet now -> over their footholds at the height they are at -> standing."""
    placed = np.column_stack([standing[:, :2], feet[:, 2]])
    return [np.asarray(feet, float), placed, np.asarray(standing, float)]


def sit_down_waypoints(feet: np.ndarray, lying_height: float) -> list:
    """Feet now -> raised to the lying height where they are (the torso down)."""
    down = np.column_stack([feet[:, :2], np.full(len(feet), lying_height)])
    return [np.asarray(feet, float), down]


class StandSit:
    """Which posture transition runs when. The planner walks in WALKING; otherwise the feet
    follow the transition (or hold, lying)."""

    def __init__(self, kin: Mapping[str, LegKinematics], standing: np.ndarray,
                 lying_height: float, max_joint_speed: float, lying: bool) -> None:
        if not max_joint_speed > 0:
            raise ValueError('max_joint_speed must be > 0')
        self.kin, self.standing = kin, np.asarray(standing, float)
        self.lying_height, self.max_joint_speed = lying_height, max_joint_speed
        self.mode = LYING if lying else WALKING
        self.transition: Optional[Transition] = None
        self.hold: Optional[np.ndarray] = None        # the feet while lying
        self.sit_from: Optional[float] = None        # a sit-down waits for the feet down

    def stand_up(self, t: float, feet: np.ndarray) -> float:
        """Start standing up at t from the feet (6, 3) where they are; returns when it is
        done. ValueError, with the reason, unless lying."""
        if self.mode != LYING:
            raise ValueError(f'{self.mode}: a stand-up starts from lying')
        self.transition = Transition(self.kin, stand_up_waypoints(np.asarray(feet, float),
                                                                  self.standing),
                                     t, self.max_joint_speed)
        self.mode = STANDING_UP
        return self.transition.end_time

    def sit_down(self, t: float, after: float = 0.0) -> None:
        """Sit down from t + after (the walk halted, its feet put down by then). ValueError
        unless walking or standing."""
        if self.mode != WALKING:
            raise ValueError(f'{self.mode}: a sit-down starts from standing or walking')
        self.mode, self.sit_from = SITTING_DOWN, t + after

    def step(self, t: float, feet: np.ndarray
             ) -> Tuple[Optional[np.ndarray], Optional[np.ndarray], bool]:
        """The feet targets (6, 3) and velocities at t (None, None while walking), and whether
        a stand-up ended at t (the walk starts). `feet`: where the feet are now (the start
        of a sit-down once the walk halted)."""
        if self.mode == WALKING:
            return None, None, False
        if self.mode == SITTING_DOWN and self.transition is None:
            if t < self.sit_from:
                return None, None, False
            self.transition = Transition(self.kin, sit_down_waypoints(
                np.asarray(feet, float), self.lying_height), t, self.max_joint_speed)
        if self.mode == LYING:
            if self.hold is None:
                self.hold = np.asarray(feet, float).copy()
            return self.hold.copy(), np.zeros_like(self.hold), False
        pos, vel = self.transition.at(t)
        if t >= self.transition.end_time:
            done = self.mode == STANDING_UP
            self.mode = WALKING if done else LYING
            self.transition = None
            self.hold = None if done else pos.copy()
            return pos, np.zeros_like(pos), done
        return pos, vel, False
