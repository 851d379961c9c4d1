"""MuJoCo simulation of the hexapod for the bridge node; no ROS.

Owns the model and data, applies position targets to the servos over one control period
(held or linearly interpolated) and reads every sensor of the robot interface in SI units and
the interface's sign conventions (docs/robot_interface.md). A Realism (realism.py) makes the
robot less ideal: its servo model, masses, payload, the ground's friction, a push, latency and
a failing leg are applied here; the sensor noise by the bridge on each snapshot.
"""
from __future__ import annotations

from collections import deque
from dataclasses import dataclass
import math
from pathlib import Path
from typing import Any, Dict, Optional, Tuple, Union

from hexapod_description.mjcf import build_mjcf
from hexapod_description.robot import JOINT_NAMES, LEGS, load_robot, physics_substeps
from hexapod_description.robot import IDEAL_SERVO, leg_joint_names, RobotParams, Servo
from hexapod_description.robot import START_POSES
import mujoco
import numpy as np

from .parameters import INTERPOLATIONS
from .realism import check_world, Realism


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
    # (gyro and accel: the last physics step's or the period's mean, realism's imu_filter)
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
                 realism: Optional[Realism] = None, servo: Optional[Servo] = None,
                 robot: Optional[RobotParams] = None) -> None:
        """servo: the model realism.servo names (robot.yaml servo_models), applied to every
        joint unless it is the ideal one (the MJCF's); robot: the robot the model was built
        from (the packaged one if None)."""
        if interpolation not in INTERPOLATIONS:
            raise ValueError(f'interpolation must be one of {INTERPOLATIONS}')
        if start_pose not in START_POSES:
            raise ValueError(f'start_pose must be one of {", ".join(START_POSES)}')
        self.model = model
        self.data = mujoco.MjData(model)
        self.realism = realism = (realism or Realism()).validate()
        self.servo = servo if realism.servo != IDEAL_SERVO else None
        self.robot = robot or load_robot()
        if realism.servo != IDEAL_SERVO and servo is None:
            raise ValueError(f'servo: the model of {realism.servo!r} is not given')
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
        self._filters(realism)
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
        self.sensor_delay, self.command_delay = realism.latency_steps(m.opt.timestep)
        self.steps = 0              # physics steps since the start
        self._apply_world()
        self.reset()

    # ------------------------------------------------------------------ a less ideal robot
    def _apply_world(self) -> None:
        """The realism's changes to the model: servo model, masses, payload, friction."""
        m, r = self.model, self.realism
        robot = m.body_rootid == self._base           # the robot's bodies
        if self.servo is not None:
            s, a, dof = self.servo, self._act, self._vadr
            m.dof_armature[dof], m.dof_damping[dof] = s.armature, s.damping
            m.dof_frictionloss[dof] = s.frictionloss
            m.actuator_gainprm[a, 0] = s.kp
            m.actuator_biasprm[a, 1], m.actuator_biasprm[a, 2] = -s.kp, -s.kv
            m.actuator_forcerange[a] = (-s.torque_limit, s.torque_limit)
        if r.mass_scale != 1.0:
            m.body_mass[robot] *= r.mass_scale
            m.body_inertia[robot] *= r.mass_scale
        if r.payload_kg:            # a point mass at the torso's centre of mass
            m.body_mass[self._base] += r.payload_kg
        if r.ground_friction:       # the feet on the ground: both sides of the contact
            feet = list(self._foot_geom)
            ground = np.flatnonzero(~robot[m.geom_bodyid])
            m.geom_friction[feet, 0] = r.ground_friction
            m.geom_friction[ground, 0] = r.ground_friction
        if self.servo is not None or r.mass_scale != 1.0 or r.payload_kg:
            mujoco.mj_setConst(m, self.data)
        self._failed = np.array([JOINT_NAMES.index(j) for j in leg_joint_names(r.failed_leg)]) \
            if r.leg_failure != 'none' else None
        self.leg_failed = False
        self._locked_at: Optional[np.ndarray] = None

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
        self._imu_ring[:] = self.data.sensordata[self._imu_index]   # the period before: still
        self._effort_ring[:] = self.data.actuator_force[self._act]
        # latency: the commands on their way (apply step, targets), the sensors read for the
        # ticks to come (tick -> readings), those before the start (the state now)
        self._commands: deque = deque()
        self._ramp = (0, self.targets.copy(), self.targets.copy())   # (from step, start, end)
        self._read: Dict[int, dict] = {}
        self._first_read = self._sensors()

    def _filters(self, realism: Realism) -> None:
        """imu_filter and effort_filter mean (realism.py): the gyro's and accelerometer's
        readings, and the servos' torques, of the last `substeps` physics steps, rings indexed
        by the step, averaged when read."""
        self._imu_mean, gyro, accel = realism.imu_filter == 'mean', 'imu_gyro', 'imu_accel'
        self._imu_index = np.r_[slice(*self._sensor[gyro]), slice(*self._sensor[accel])]
        self._imu_ring = np.zeros((self.substeps, len(self._imu_index)))
        self._effort_mean = realism.effort_filter == 'mean'
        self._effort_ring = np.zeros((self.substeps, len(JOINT_NAMES)))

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
        m, d, r = self.model, self.data, self.realism
        start = d.ctrl[self._act].copy()
        loads, times, sensordata, power = self._loads, self._load_time, d.sensordata, \
            self._power
        late = bool(self.command_delay)
        if late:                    # this tick's targets reach the servos that much later
            self._commands.append((self.steps + self.command_delay, self.targets.copy()))
        for k in range(1, self.substeps + 1):
            if late:
                d.ctrl[self._act] = self._delayed_ctrl()
            elif self.interpolation == 'linear':
                d.ctrl[self._act] = start + (self.targets - start) * (k / self.substeps)
            else:
                d.ctrl[self._act] = self.targets
            if self._failed is not None:
                self._fail_leg()
            if self.servo is not None and self.servo.no_load_speed:
                # the servo's torque-speed line (robot.Servo.torque_range)
                lo, hi = self.servo.torque_range(d.qvel[self._vadr])
                m.actuator_forcerange[self._act, 0], m.actuator_forcerange[self._act, 1] = lo, hi
            times[k - 1] = d.time       # the sensors mj_step computes are of this state
            if r.push_force_n:          # a push on the torso (realism.py)
                d.xfrc_applied[self._base, :2] = r.push_force(d.time)
            mujoco.mj_step(m, d)
            self.steps += 1
            if self._imu_mean:
                self._imu_ring[self.steps % self.substeps] = sensordata[self._imu_index]
            if self._effort_mean:
                self._effort_ring[self.steps % self.substeps] = d.actuator_force[self._act]
            if self.sensor_delay and (self.steps + self.sensor_delay) % self.substeps == 0:
                self._read[(self.steps + self.sensor_delay) // self.substeps] = \
                    self._sensors()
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

    def _delayed_ctrl(self) -> np.ndarray:
        """The servos' targets at this physics step under the command latency: the latest
        command that has arrived, held or ramped over a period from its arrival."""
        while self._commands and self._commands[0][0] <= self.steps:
            _, targets = self._commands.popleft()
            self._ramp = (self.steps, self.data.ctrl[self._act].copy(), targets)
        since, start, end = self._ramp
        if self.interpolation == 'linear':
            return start + (end - start) * min(1.0, (self.steps - since + 1) / self.substeps)
        return end

    def _fail_leg(self) -> None:
        """From failure_time on: the failed leg's servos off (limp) or holding where they
        were, deaf to commands (locked)."""
        d = self.data
        if not self.leg_failed and d.time >= self.realism.failure_time:
            self.leg_failed = True
            if self.realism.leg_failure == 'limp':
                for j in self._failed:
                    self.set_torque(int(j), False)
            else:
                self._locked_at = d.qpos[self._qadr[self._failed]].copy()
        if self._locked_at is not None:
            d.ctrl[self._act[self._failed]] = self._locked_at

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

    def _sensors(self) -> dict:
        """What the robot's sensors read now (the Snapshot's sensor fields, copies; the sensor
        latency delays these, the rest of a Snapshot is ground truth)."""
        d = self.data
        sd = d.sensordata

        def sens(key):
            a, b = self._sensor[key]
            return sd[a:b]

        if self._imu_mean:
            mean = self._imu_ring.mean(axis=0)
            gyro, accel = mean[:3], mean[3:]
        else:
            gyro, accel = sens('imu_gyro').copy(), sens('imu_accel').copy()
        return dict(
            position=d.qpos[self._qadr].copy(),
            velocity=d.qvel[self._vadr].copy(),
            effort=self._effort_ring.mean(axis=0) if self._effort_mean else
            d.actuator_force[self._act].copy(),
            # MuJoCo reports the force of the parent (tibia) on the foot body; the load cell
            # reads the foot's load on the leg, the opposite.
            foot_force=-np.array([sens((leg, 'force')) for leg in LEGS]),
            foot_torque=-np.array([sens((leg, 'torque')) for leg in LEGS]),
            imu_quat=sens('imu_quat').copy(),
            imu_gyro=gyro, imu_accel=accel)

    def snapshot(self) -> Snapshot:
        """The tick's ground truth, and its sensors as read sensor_latency_ms earlier."""
        d = self.data
        if self.sensor_delay:
            tick = self.steps // self.substeps
            read = self._read.pop(tick, None) or self._first_read
            for old in [k for k in self._read if k < tick]:
                del self._read[old]
        else:
            read = self._sensors()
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
            base_position=d.xpos[self._base].copy(),
            base_quat=d.xquat[self._base].copy(),
            foot_world=d.site_xpos[self._foot_site].copy(),
            foot_contact=contact,
            foot_contact_force=cforce,
            **read)


def make_sim(scene: str, control_period: float, interpolation: str = 'hold',
             timestep: Optional[float] = None,
             robot_path: Union[str, Path, None] = None,
             start_pose: str = 'standing', realism: Optional[Realism] = None) -> SimCore:
    """Load a scene and wrap it in a SimCore (with the realism's servo model, from the
    robot's robot.yaml; its values checked as an experiment's are: realism.check_world)."""
    robot = load_robot(robot_path) if robot_path else load_robot()
    model = load_model(scene, robot, timestep)
    servo = None
    if realism is not None:
        check_world(realism, {}, math.inf, model.opt.timestep, robot)
        if realism.servo != IDEAL_SERVO:
            servo = robot.servo_model(realism.servo)
    return SimCore(model, control_period, interpolation, start_pose, realism, servo, robot)


def ground_truth_messages(stamp: Any, s: Snapshot, sim: SimCore) -> Tuple[Any, Any, Any]:
    """A tick's simulator ground truth as its messages (plain message classes, no rclpy):
    /sim/feet (FeetGroundTruth, world), /sim/foot_loads (FootLoads), /sim/joint_work
    (JointWork)."""
    from geometry_msgs.msg import Point
    from hexapod_msgs.msg import FeetGroundTruth, FootLoads, JointWork
    f = FeetGroundTruth()
    f.header.stamp, f.header.frame_id = stamp, 'world'
    f.legs = list(LEGS)
    f.positions = [Point(x=x, y=y, z=z) for x, y, z in s.foot_world.tolist()]
    f.contact = s.foot_contact.tolist()
    f.normal_force = s.foot_contact_force.tolist()
    loads = FootLoads(legs=list(LEGS), threshold=sim.force_threshold,
                      peak_load=sim.peak_load.tolist(), crossing_time=sim.crossing_time.tolist())
    loads.header.stamp = stamp
    work = JointWork(positive_work=sim.positive_work, absolute_work=sim.absolute_work)
    work.header.stamp = stamp
    return f, loads, work
