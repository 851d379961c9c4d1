"""MuJoCo simulation of the hexapod for the bridge node; no ROS.

Owns the model and data, applies position targets to the servos over one control period
(held or linearly interpolated) and reads every sensor of the robot interface in SI units and
the interface's sign conventions (docs/robot_interface.md).
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Dict, Optional, Union

from hexapod_description.mjcf import build_mjcf
from hexapod_description.robot import JOINT_NAMES, LEGS, load_robot, physics_substeps
from hexapod_description.robot import RobotParams, START_POSES
import mujoco
import numpy as np

from .parameters import INTERPOLATIONS
from .realism import Realism


def joint_work(power: np.ndarray, dt: float) -> tuple:
    """(positive, absolute) mechanical work (J) of joint powers `power` (W; a row per physics
    step, a column per joint: actuator force x joint velocity) over steps of dt s: the sums of
    max(P, 0) dt and |P| dt (JointWork.msg)."""
    p = np.asarray(power, float)
    return float(np.clip(p, 0.0, None).sum() * dt), float(np.abs(p).sum() * dt)


# MuJoCo resets the data to qpos0 by itself on these; the bridge resets to the keyframe instead
_DIVERGENCE = (mujoco.mjtWarning.mjWARN_BADQPOS, mujoco.mjtWarning.mjWARN_BADQVEL,
               mujoco.mjtWarning.mjWARN_BADQACC)


@dataclass
class Snapshot:
    """Everything the bridge publishes for one tick (arrays are copies)."""

    time: float
    position: np.ndarray         # (18,) rad, JOINT_NAMES order
    velocity: np.ndarray         # (18,) rad/s
    effort: np.ndarray           # (18,) N m, servo torque
    foot_force: np.ndarray       # (6, 3) N, load of the foot on the leg, {leg}_foot frame
    foot_torque: np.ndarray      # (6, 3) N m, same convention
    base_position: np.ndarray    # (3,) m, world
    base_quat: np.ndarray        # (4,) w x y z, world <- base_link
    imu_quat: np.ndarray         # (4,) w x y z
    imu_gyro: np.ndarray         # (3,) rad/s, base_link
    imu_accel: np.ndarray        # (3,) m/s^2, base_link (specific force: +g up at rest)
    foot_world: np.ndarray       # (6, 3) m
    foot_contact: np.ndarray     # (6,) bool
    foot_contact_force: np.ndarray  # (6,) N, solver normal force


def load_model(scene: str, robot: Optional[RobotParams] = None,
               timestep: Optional[float] = None) -> mujoco.MjModel:
    """Compile a scene spec (see hexapod_description.scenes) or an MJCF file path.

    A file must contain the hexapod with the names of the generated model (e.g. a file
    written by ``hexapod_description mjcf -o``).
    """
    if scene.endswith('.xml'):
        path = Path(scene)
        if not path.is_file():
            raise FileNotFoundError(f'scene file not found: {scene}')
        model = mujoco.MjModel.from_xml_path(str(path))
    else:
        model = mujoco.MjModel.from_xml_string(build_mjcf(robot or load_robot(), scene))
    if timestep is not None:
        if not timestep > 0:
            raise ValueError(f'physics timestep must be > 0, got {timestep}')
        model.opt.timestep = timestep
    missing = [j for j in JOINT_NAMES if mujoco.mj_name2id(
        model, mujoco.mjtObj.mjOBJ_JOINT, j) < 0]
    if missing:
        raise ValueError(f'scene {scene}: the model lacks joints {missing}')
    return model


class SimCore:
    """One MuJoCo model + data, stepped a control period at a time."""

    def __init__(self, model: mujoco.MjModel, control_period: float,
                 interpolation: str = 'hold', start_pose: str = 'standing',
                 realism: Optional[Realism] = None) -> None:
        if interpolation not in INTERPOLATIONS:
            raise ValueError(f'interpolation must be one of {INTERPOLATIONS}')
        if start_pose not in START_POSES:
            raise ValueError(f'start_pose must be one of {", ".join(START_POSES)}')
        self.model = model
        self.data = mujoco.MjData(model)
        self.realism = realism if realism is not None and realism.push_force_n else None
        self.substeps = physics_substeps(control_period, model.opt.timestep)
        self.control_period = control_period
        self.interpolation = interpolation
        m = model
        jid = [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, j) for j in JOINT_NAMES]
        self._qadr = np.array([m.jnt_qposadr[i] for i in jid])
        self._vadr = np.array([m.jnt_dofadr[i] for i in jid])
        self._act = np.array([mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_ACTUATOR, f'{j}_servo')
                              for j in JOINT_NAMES])
        self.limits: Dict[str, tuple] = {j: tuple(m.jnt_range[i]) for j, i in
                                         zip(JOINT_NAMES, jid)}
        self._sensor = {}
        for leg in LEGS:
            for kind in ('force', 'torque'):
                s = m.sensor(f'{leg}_foot_{kind}')
                self._sensor[(leg, kind)] = (s.adr[0], s.adr[0] + 3)
        for name in ('imu_quat', 'imu_gyro', 'imu_accel'):
            s = m.sensor(name)
            self._sensor[name] = (s.adr[0], s.adr[0] + s.dim[0])
        self._foot_geom = {mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, f'{leg}_foot_geom'): i
                           for i, leg in enumerate(LEGS)}
        self._foot_site = [m.site(f'{leg}_foot').id for leg in LEGS]
        # each foot's normal load over the physics steps of a period (FootLoads): the load
        # cell's force z (sensordata is the foot's force on the leg's parent, negated), one
        # row per step, the peaks and crossings computed once per period
        self._load_index = np.array([self._sensor[(leg, 'force')][0] + 2 for leg in LEGS])
        self._loads = np.zeros((self.substeps, len(LEGS)))
        self._power = np.zeros((self.substeps, len(JOINT_NAMES)))   # W, per step and joint
        self.positive_work = self.absolute_work = 0.0      # J, over the last period
        self._load_time = np.zeros(self.substeps)
        self.force_threshold = 1.0    # N: the legs' force_threshold (the bridge sets it)
        self.peak_load = np.zeros(len(LEGS))
        self.crossing_time = np.full(len(LEGS), np.nan)
        self._base = m.body('base_link').id
        self._key = m.key(START_POSES[start_pose]).id if m.nkey else None
        self.physics_resets = 0
        self.reset()

    def set_torque(self, joint: int, enabled: bool) -> None:
        """Servo torque on/off (index in JOINT_NAMES): off zeroes the actuator's gains, so
        the joint is driven by nothing but gravity, contacts and its passive damping."""
        a = self._act[joint]
        m = self.model
        if not hasattr(self, '_gains'):
            self._gains = (m.actuator_gainprm.copy(), m.actuator_biasprm.copy())
        if enabled:
            m.actuator_gainprm[a] = self._gains[0][a]
            m.actuator_biasprm[a] = self._gains[1][a]
        else:
            m.actuator_gainprm[a, 0] = 0.0
            m.actuator_biasprm[a, :3] = 0.0

    def reset(self) -> None:
        """Back to the start keyframe, standing or lying (the sim clock keeps running)."""
        t = self.data.time
        if self._key is not None:
            mujoco.mj_resetDataKeyframe(self.model, self.data, self._key)
        else:
            mujoco.mj_resetData(self.model, self.data)
        self.data.time = t
        self.targets = self.data.qpos[self._qadr].copy()
        self.data.ctrl[self._act] = self.targets
        mujoco.mj_forward(self.model, self.data)
        self._last_load = -self.data.sensordata[self._load_index]

    @property
    def time(self) -> float:
        return float(self.data.time)

    def set_targets(self, targets: Dict[str, float]) -> None:
        """New position targets by joint name (already validated); others are kept."""
        for i, name in enumerate(JOINT_NAMES):
            if name in targets:
                self.targets[i] = targets[name]

    def advance(self) -> bool:
        """Step one control period. Returns False when the physics diverged (the state is
        then reset to the keyframe and counted in physics_resets)."""
        m, d = self.model, self.data
        start = d.ctrl[self._act].copy()
        loads, times, sensordata, power = self._loads, self._load_time, d.sensordata, \
            self._power
        for k in range(1, self.substeps + 1):
            if self.interpolation == 'linear':
                d.ctrl[self._act] = start + (self.targets - start) * (k / self.substeps)
            else:
                d.ctrl[self._act] = self.targets
            times[k - 1] = d.time       # the sensors mj_step computes are of this state
            if self.realism is not None:          # a push on the torso (realism.py)
                d.xfrc_applied[self._base, :2] = self.realism.push_force(d.time)
            mujoco.mj_step(m, d)
            loads[k - 1] = sensordata[self._load_index]
            # the servo's torque of this step times the joint's velocity it produced
            power[k - 1] = d.actuator_force[self._act] * d.qvel[self._vadr]
        self._foot_loads()
        self.positive_work, self.absolute_work = joint_work(power, m.opt.timestep)
        diverged = any(d.warning[w].number > 0 for w in _DIVERGENCE)
        if diverged or not (np.isfinite(d.qpos).all() and np.isfinite(d.qvel).all()):
            self.physics_resets += 1
            for w in _DIVERGENCE:
                d.warning[w].number = 0
            self.reset()
            return False
        return True

    def _foot_loads(self) -> None:
        """peak_load and crossing_time of the period just stepped (see FootLoads.msg)."""
        load = -self._loads
        self.peak_load = load.max(axis=0)
        above = load > self.force_threshold
        before = np.vstack([self._last_load[None, :] > self.force_threshold, above[:-1]])
        rose = above & ~before
        first = rose.argmax(axis=0)
        self.crossing_time = np.where(rose.any(axis=0), self._load_time[first], np.nan)
        self._last_load = load[-1].copy()

    def snapshot(self) -> Snapshot:
        d = self.data
        sd = d.sensordata

        def sens(key):
            a, b = self._sensor[key]
            return sd[a:b]

        contact = np.zeros(len(LEGS), bool)
        cforce = np.zeros(len(LEGS))
        f6 = np.zeros(6)
        for i in range(d.ncon):
            c = d.contact[i]
            for g in (c.geom1, c.geom2):
                leg = self._foot_geom.get(g)
                if leg is not None:
                    mujoco.mj_contactForce(self.model, d, i, f6)
                    contact[leg] = True
                    cforce[leg] += f6[0]
        return Snapshot(
            time=float(d.time),
            position=d.qpos[self._qadr].copy(),
            velocity=d.qvel[self._vadr].copy(),
            effort=d.actuator_force[self._act].copy(),
            # MuJoCo reports the force of the parent (tibia) on the foot body; the load cell
            # reads the foot's load on the leg, the opposite.
            foot_force=-np.array([sens((leg, 'force')) for leg in LEGS]),
            foot_torque=-np.array([sens((leg, 'torque')) for leg in LEGS]),
            base_position=d.xpos[self._base].copy(),
            base_quat=d.xquat[self._base].copy(),
            imu_quat=sens('imu_quat').copy(),
            imu_gyro=sens('imu_gyro').copy(),
            imu_accel=sens('imu_accel').copy(),
            foot_world=d.site_xpos[self._foot_site].copy(),
            foot_contact=contact,
            foot_contact_force=cforce,
        )


def make_sim(scene: str, control_period: float, interpolation: str = 'hold',
             timestep: Optional[float] = None,
             robot_path: Union[str, Path, None] = None,
             start_pose: str = 'standing', realism: Optional[Realism] = None) -> SimCore:
    """Load a scene and wrap it in a SimCore."""
    robot = load_robot(robot_path) if robot_path else None
    return SimCore(load_model(scene, robot, timestep), control_period, interpolation,
                   start_pose, realism)
