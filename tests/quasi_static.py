"""A quasi-static kinematic hexapod for pure tests of the controller; no ROS, no physics.

The torso is a rigid body carried by the feet that stand on the ground: a foot that touches
the ground is pinned there (no slip), the torso's pose is the rigid fit (Kabsch) of the feet's
commanded positions in base_link onto their pins, a foot executing a swing is unpinned, and
with fewer than three pinned feet the torso drops straight down until a third touches. Servos
are perfect and one tick late (the joints of a tick are the IK of the previous command), a
pinned foot carries an equal share of the weight along its tibia axis. What this leaves out
(dynamics, compliance, slip but where a test makes a foot slide) is what a pure test of the
controller's geometry does not need.
"""
from __future__ import annotations

from typing import Callable, Dict, List, Optional

from hexapod_description.kinematics import LegKinematics
from hexapod_description.robot import LEGS, load_robot
from hexapod_gait_planner.gait import GaitParams, GaitPlanner
from hexapod_gait_planner.posture import plane_height, PostureController, PostureParams
from hexapod_leg_controller.contact import SWING
from hexapod_leg_controller.leg import LegController, LegParams, LegTick
import numpy as np

WEIGHT = 13.2      # N


def kabsch(body: np.ndarray, world: np.ndarray):
    """R, p minimising |R body_i + p - world_i|^2."""
    cb, cw = body.mean(axis=0), world.mean(axis=0)
    h = (body - cb).T @ (world - cw)
    u, _, vt = np.linalg.svd(h)
    d = np.sign(np.linalg.det(vt.T @ u.T))
    r = vt.T @ np.diag([1.0, 1.0, d]) @ u.T
    return r, cw - r @ cb


def quat_wxyz(r: np.ndarray) -> np.ndarray:
    w = 0.5 * np.sqrt(max(1e-12, 1 + r[0, 0] + r[1, 1] + r[2, 2]))
    return np.array([w, (r[2, 1] - r[1, 2]) / (4 * w), (r[0, 2] - r[2, 0]) / (4 * w),
                     (r[1, 0] - r[0, 1]) / (4 * w)])


class QuasiStaticHexapod:

    def __init__(self, rate: float = 100.0, leg_params: LegParams = LegParams(),
                 posture: Optional[PostureParams] = None,
                 ground: Callable[[float, float], float] = lambda x, y: 0.0) -> None:
        robot = load_robot()
        self.dt = 1.0 / rate
        self.home = {leg: robot.standing_foot(leg) for leg in LEGS}
        self.kin = {leg: LegKinematics(robot, leg) for leg in LEGS}
        self.planner = GaitPlanner(GaitParams(start_time=0.5), self.home)
        self.legs = {leg: LegController(self.kin[leg], leg_params, self.dt) for leg in LEGS}
        self.posture = None if posture is None else PostureController(
            posture, -float(np.mean([h[2] for h in self.home.values()])))
        self.ground = ground
        self.r = np.eye(3)
        self.p = np.array([0.0, 0.0, -float(np.mean([h[2] for h in self.home.values()]))])
        self.cmd = {leg: self.home[leg].copy() for leg in LEGS}
        self.pins: Dict[str, Optional[np.ndarray]] = {
            leg: self.world(self.home[leg]) for leg in LEGS}
        self.k = 0
        self.log: List[dict] = []

    def world(self, p_body: np.ndarray) -> np.ndarray:
        return self.r @ p_body + self.p

    def pitch(self) -> float:
        return float(np.arcsin(np.clip(-self.r[2, 0], -1, 1)))

    def step(self) -> None:
        t = self.k * self.dt
        joints = {leg: self.kin[leg].ik(self.cmd[leg]).angles for leg in LEGS}
        pinned = [leg for leg in LEGS if self.pins[leg] is not None]
        force = {leg: np.array([0.0, 0.0, WEIGHT / len(pinned) if leg in pinned else 0.0])
                 for leg in LEGS}
        if self.posture is not None:
            feet = np.array([self.kin[leg].fk(joints[leg]) for leg in LEGS])
            twist = self.posture.update(feet, [force[leg][2] for leg in LEGS],
                                        quat_wxyz(self.r))
            plane = self.posture.plane
            self.planner.set_walk_plane(
                None if plane is None else lambda x, y: plane_height(plane, x, y))
            self.planner.move_feet(twist.foot_velocity, self.dt if self.k else 0.0)
        out = {}
        for leg in LEGS:
            target = self.planner.target(leg, t)
            tick = LegTick(t, target.phase, target.progress, target.index, target.position,
                           target.stance_velocity)
            out[leg] = self.legs[leg].step(tick, force[leg], joints[leg])
            self.cmd[leg] = out[leg].commanded_position
            if out[leg].phase == SWING:
                self.pins[leg] = None
        self._carry()
        self.log.append(dict(t=t, z=self.p[2], pitch=self.pitch(),
                             offsets={leg: out[leg].reactive_offset[2] for leg in LEGS}))
        self.k += 1

    def _carry(self) -> None:
        pinned = [leg for leg in LEGS if self.pins[leg] is not None]
        if len(pinned) >= 3:
            self.r, self.p = kabsch(np.array([self.cmd[leg] for leg in pinned]),
                                    np.array([self.pins[leg] for leg in pinned]))
        while True:
            free = [leg for leg in LEGS if self.pins[leg] is None]
            above = {leg: self.world(self.cmd[leg])[2] - self.ground(*self.world(
                self.cmd[leg])[:2]) for leg in free}
            for leg, h in above.items():
                if h <= 0:
                    w = self.world(self.cmd[leg])
                    self.pins[leg] = np.array([w[0], w[1], self.ground(w[0], w[1])])
            if sum(pin is not None for pin in self.pins.values()) >= 3 or not above:
                return
            self.p[2] -= max(min(above.values()), 1e-6)     # falls onto its next foot

    def slip(self, leg: str, dz: float) -> None:
        """The pinned foot `leg` slides down by dz (off an edge)."""
        self.pins[leg] = self.pins[leg] - np.array([0.0, 0.0, dz])
        self._carry()

    def run_until(self, t: float) -> None:
        while self.k * self.dt < t - 1e-9:
            self.step()
