"""The planner's body behaviours beyond the paper, one tick at a time; no ROS.

On each tick, from what the robot senses (its joint angles, its feet's normal loads, its IMU):
first the tip-over guard (guard.py), which halts the walk for good once it trips; then, while
walking, posture control (posture.py), which moves the planner's stance feet and footholds.
The planner node parses the messages and calls step(); a tick whose inputs are missing or
invalid is stepped with none (no correction, the guard not consulted).
"""
from __future__ import annotations

from dataclasses import dataclass
import math
from typing import Mapping, Optional, Sequence

from hexapod_description.kinematics import LegKinematics
from hexapod_description.robot import LEGS
import numpy as np

from .adaptation import StrideAdaptation
from .gait import GaitPlanner
from .guard import TipOverGuard, Trip
from .posture import BodyPose, plane_height, POSE_BOUNDS, PostureController


# m inside a leg's target radius (what it takes, kinematics.target_radius) from which a stance
# foot holds the body's twist: more than a tick's motion of a stance foot (the height loop's
# 0.03 m/s, the stroke, a tilt); and inside which every target is kept
HOLD_MARGIN = 0.005
CLAMP_MARGIN = 0.001


@dataclass
class Senses:
    """One tick's inputs: each leg's joint angles (3,), each foot's normal load (N, LEGS
    order), the IMU's orientation (w, x, y, z) and angular velocity (rad/s, base_link)."""

    joints: Mapping[str, np.ndarray]
    loads: Sequence[float]
    imu_quat: Sequence[float]
    imu_gyro: Sequence[float]

    def problem(self) -> str:
        """Why these inputs cannot be used ('' when they can)."""
        if set(self.joints) != set(LEGS) or len(self.loads) != len(LEGS):
            return 'not every leg'
        values = [*np.concatenate([np.asarray(self.joints[leg], float) for leg in LEGS]),
                  *self.loads, *self.imu_quat, *self.imu_gyro]
        if not all(math.isfinite(float(v)) for v in values):
            return 'non-finite joint angles, loads or IMU'
        if abs(math.sqrt(sum(float(c) ** 2 for c in self.imu_quat)) - 1.0) > 1e-3:
            return 'IMU orientation not a unit quaternion'
        return ''


class BodyController:

    def __init__(self, planner: GaitPlanner, kinematics: Mapping[str, LegKinematics],
                 posture: Optional[PostureController] = None,
                 guard: Optional[TipOverGuard] = None,
                 adaptation: Optional[StrideAdaptation] = None) -> None:
        self.planner, self.kin = planner, kinematics
        self.posture, self.guard, self.adaptation = posture, guard, adaptation
        self.reach_holds = 0            # ticks whose twist was held (a foot beyond reach)
        if posture is not None:         # a target a leg would refuse: at the edge of what
            self.planner.reach = {      # it takes
                leg: (np.asarray(k.mount, float), k.target_radius - CLAMP_MARGIN)
                for leg, k in kinematics.items()}

    def command_pose(self, pose: BodyPose) -> None:
        """A body pose command: the posture's reference from now on. ValueError with the reason
        when it is refused: beyond POSE_BOUNDS, or a leg could not reach its standing foot
        (the planner's home) under it."""
        if self.posture is None:
            raise ValueError('posture control is off')
        problem = pose.problem()
        if not problem:
            home = np.array([self.planner.home[leg] for leg in LEGS])
            for leg, foot in zip(LEGS, pose.feet_at(home)):
                if not self.kin[leg].ik(foot).reachable:
                    problem = f'leg {leg} cannot reach its foot under it (workspace)'
                    break
        if problem:
            raise ValueError(problem)
        self.posture.command(pose)

    @property
    def trip(self) -> Optional[Trip]:
        return None if self.guard is None else self.guard.trip

    def step(self, t: float, dt: float, senses: Optional[Senses]) -> None:
        """Before the planner's targets of tick t (dt s after the last one)."""
        if senses is not None and senses.problem():
            raise ValueError(f'body inputs refused: {senses.problem()}')
        if self.guard is not None and senses is not None and self.trip is None:
            if self.guard.update(t, senses.imu_quat, senses.imu_gyro) is not None:
                self.planner.halt(t)
        if self.posture is None:
            return
        if senses is None or self.planner.halted_at is not None:
            self.planner.move_feet(None, dt)
            self.forget_swings()
            return
        feet = np.array([self.kin[leg].fk(np.asarray(senses.joints[leg], float))
                         for leg in LEGS])
        if self.adaptation is not None:
            self._adapt(dt, feet)
        twist = self.posture.update(feet, senses.loads, senses.imu_quat, dt,
                                    hold=self._beyond_reach())
        self.planner.footprint_yaw = self.posture.yaw
        plane = self.posture.plane
        self.planner.set_walk_plane(
            None if plane is None else lambda x, y: plane_height(plane, x, y))
        self.planner.move_feet(twist.foot_velocity, dt)

    def forget_swings(self) -> None:
        """The swings stride adaptation was following end unread (a tick without senses, a
        halt, a gait restarted): no (A1) reading of a swing against its old foothold."""
        if self.adaptation is not None:
            self.adaptation.forget()

    def _beyond_reach(self) -> bool:
        """A stance foot's last target is within HOLD_MARGIN of what its leg takes
        (kinematics.target_radius from its mount; beyond it the leg refuses the target and the
        walk ends): counted in `reach_holds`. Holding at the femur and tibia's own shell
        instead would change walks that succeed (case4_posture on gaps, 0.75, seed 1: 0.45 m
        instead of 0.30), and every campaign published with them."""
        for leg, p in self.planner.last_stance_positions().items():
            k = self.kin[leg]
            d = p - k.mount
            if math.sqrt(float(d @ d)) > k.target_radius - HOLD_MARGIN:
                self.reach_holds += 1
                return True
        return False

    def _adapt(self, dt: float, feet: np.ndarray) -> None:
        """Stride adaptation (adaptation.py) from this tick's feet and the last targets: the
        rise of the swings that start from now, and of the torso's height reference (within
        the pose bounds over a commanded height)."""
        self.adaptation.update(dt, feet, self.planner.last_swing_ends())
        self.planner.swing_rise = self.adaptation.step_rise
        room = max(POSE_BOUNDS['height'] - self.posture.reference.height, 0.0)
        self.posture.rise = min(self.adaptation.body_rise, room)
