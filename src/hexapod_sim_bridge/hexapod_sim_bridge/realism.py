"""A simulated robot less ideal than MuJoCo's: servo models, sensor noise and bias,
encoder quantisation, latency, pushes, a payload, the ground's friction, a failing leg, and
worlds drawn from ranges; no ROS.

What a real robot's sensors add to the truth, per tick, seeded from the run's seed so that a
run stays bit-identical when repeated (MuJoCo has no sensor noise since 3.1.4; MuJoCo
Playground adds it to the observations the same way):

    F_meas = F + b_F + n_F,   n_F ~ N(0, force_noise_n^2) per axis, b_F ~ N(0, force_bias_n^2)
                                                          drawn once per foot and axis
    w_meas = w + b_w + n_w,   n_w ~ N(0, gyro_noise^2),   b_w ~ N(0, gyro_bias^2) once a run
    a_meas = a + b_a + n_a,   n_a ~ N(0, accel_noise^2),  b_a ~ N(0, accel_bias^2) once a run
    q_meas = r round(q / r),  r = encoder_resolution, or the servo model's (0: exact)

The IMU's orientation is left exact (the bridge reports the simulator's; a robot's estimator
is out of scope here). imu_filter says what a tick's gyro and accelerometer readings are:

    sample:  w_k = w(t_k - dt)                      the physics step before the tick (a point)
    mean:    w_k = (1/N) sum_{i=1..N} w(t_k - i dt)  the mean of the period's N physics steps

`mean` is what an IMU reports when its digital low-pass (anti-alias) filter is set below half
the rate it is read at and its output decimated to it (the MPU-6000's DLPF_CFG, register 26,
and the BMI088's ODR/bandwidth, ACC_CONF and GYRO_BANDWIDTH, trade bandwidth for delay the
same way; a boxcar of one read period is the simplest such filter): the period's rotation is
then N dt w_k = integral of w, exactly what an attitude filter integrates, where a point
sample aliases the servos' oscillation at the tick (docs/odometry.md). `sample` is the default
because Table 1's bags and the published campaigns were recorded with it.

Latency (sim_core.SimCore): the sensors published at a tick are those of sensor_latency_ms
earlier, a tick's commands reach the servos command_latency_ms later, both
whole physics steps (a bus and a sensor board add them; lockstep stays exact). The ground
truth (/body/pose, /sim/*) is never delayed nor noisy: the measures read it.

A push is a horizontal force on the torso, force_n along direction_deg (0: +x world, 90: +y),
from time for duration seconds. payload_kg is a point mass at the torso's centre of mass;
mass_scale scales every body of the robot (mass and inertia); ground_friction is the sliding
friction of the feet on the ground (0: the scene's own). leg_failure makes failed_leg limp
(torque off) or locked (holding where it was, deaf to commands) from failure_time on.

Defaults are the ideal robot: nothing drawn, nothing changed, the paper's runs unchanged.
"""
from __future__ import annotations

from dataclasses import dataclass, fields, replace
import math
from typing import Any, Dict, Mapping, Optional, Tuple

from hexapod_description.leg_statics import FootForceEstimator
from hexapod_description.parameters import check_bounds
from hexapod_description.robot import IDEAL_SERVO, LEGS, load_robot
import numpy as np

# name: (range) of each numeric parameter, the bridge's and the experiment's `realism:` section
REALISM_BOUNDS = dict(force_noise_n=(0.0, 100.0), force_bias_n=(0.0, 100.0),
                      gyro_noise=(0.0, 10.0), gyro_bias=(0.0, 10.0),
                      accel_noise=(0.0, 100.0), accel_bias=(0.0, 100.0),
                      encoder_resolution=(0.0, 0.1),
                      sensor_latency_ms=(0.0, 1000.0), command_latency_ms=(0.0, 1000.0),
                      push_time=(0.0, 86400.0),
                      push_force_n=(0.0, 500.0), push_duration=(0.0, 60.0),
                      push_direction_deg=(-360.0, 360.0), payload_kg=(0.0, 100.0),
                      mass_scale=(0.1, 10.0), ground_friction=(0.0, 5.0),
                      failure_time=(0.0, 86400.0))
LEG_FAILURES = ('none', 'limp', 'locked')
IMU_FILTERS = ('sample', 'mean')     # a tick's gyro and accelerometer: see the module's doc
EFFORT_FILTERS = IMU_FILTERS         # a tick's servo torques, the same two
FOOT_FORCES = ('load_cell', 'estimated')    # what /feet/<leg>/wrench carries
# name: choices of each string parameter (the servo models: the packaged robot's)
REALISM_CHOICES = dict(servo=tuple(load_robot().servo_models), leg_failure=LEG_FAILURES,
                       failed_leg=LEGS, imu_filter=IMU_FILTERS,
                       effort_filter=EFFORT_FILTERS, foot_force=FOOT_FORCES)
LATENCIES = ('sensor_latency_ms', 'command_latency_ms')
# the salt of the draw of a randomised world (a run's seed and this): apart from the scene's
# and the sensor noise's streams
WORLD_SALT = 0x24


@dataclass(frozen=True)
class Realism:
    servo: str = IDEAL_SERVO          # robot.yaml servo model
    force_noise_n: float = 0.0         # N, standard deviation
    force_bias_n: float = 0.0          # N, standard deviation of the per-foot bias
    gyro_noise: float = 0.0            # rad/s
    gyro_bias: float = 0.0             # rad/s, standard deviation of the run's bias
    accel_noise: float = 0.0           # m/s^2
    accel_bias: float = 0.0            # m/s^2, standard deviation of the run's bias
    encoder_resolution: float = 0.0    # rad (0: the servo model's)
    sensor_latency_ms: float = 0.0     # ms, whole physics steps
    command_latency_ms: float = 0.0    # ms, whole physics steps
    push_time: float = 0.0             # s
    push_force_n: float = 0.0          # N
    push_duration: float = 0.0         # s
    push_direction_deg: float = 0.0    # deg, world
    payload_kg: float = 0.0            # kg, on the torso
    mass_scale: float = 1.0            # every body of the robot
    ground_friction: float = 0.0       # sliding; 0: the scene's
    leg_failure: str = 'none'          # none, limp, locked
    failed_leg: str = 'lf'
    failure_time: float = 0.0          # s, sim time
    imu_filter: str = 'sample'         # sample (a point) or mean (of the period's steps)
    effort_filter: str = 'sample'      # the servos' torques: sample or mean, as imu_filter
    foot_force: str = 'load_cell'      # load_cell, or estimated from the servos' torques

    def validate(self) -> 'Realism':
        check_bounds(self, REALISM_BOUNDS)
        for name, choices in REALISM_CHOICES.items():
            if getattr(self, name) not in choices:
                raise ValueError(f'{name} must be one of {", ".join(choices)}, got '
                                 f'{getattr(self, name)!r}')
        if self.foot_force == 'estimated' and (self.force_noise_n or self.force_bias_n):
            raise ValueError('force_noise_n, force_bias_n: a load cell\'s; with foot_force '
                             'estimated there is none (the estimate replaces its reading)')
        return self

    @property
    def sensors(self) -> bool:
        """Noise, bias or quantisation on the sensors."""
        return any((self.force_noise_n, self.force_bias_n, self.gyro_noise, self.gyro_bias,
                    self.accel_noise, self.accel_bias, self.encoder_resolution))

    def push_force(self, t: float) -> Tuple[float, float]:
        """The push's world force (x, y) at sim time t (zero outside it)."""
        if not (self.push_force_n and self.push_time <= t < self.push_time +
                self.push_duration):
            return 0.0, 0.0
        a = math.radians(self.push_direction_deg)
        return self.push_force_n * math.cos(a), self.push_force_n * math.sin(a)

    def latency_steps(self, physics_dt: float) -> Tuple[int, int]:
        """(sensor, command) latency in physics steps; ValueError naming the latency that is
        not a whole number of them."""
        return tuple(latency_steps(getattr(self, k), physics_dt, k) for k in LATENCIES)


def latency_steps(ms: float, physics_dt: float, name: str) -> int:
    """`ms` as a whole number of physics steps of physics_dt s (ValueError naming `name`)."""
    steps = ms * 1e-3 / physics_dt
    n = int(round(steps))
    if abs(steps - n) > 1e-6:
        raise ValueError(f'{name}: {ms:g} ms is not a whole number of physics steps '
                         f'({physics_dt * 1e3:g} ms each)')
    return n


def latency_step_range(name: str, lo: float, hi: float, physics_dt: float) -> Tuple[int, int]:
    """The whole physics steps a latency range [lo, hi] ms holds (first, last); ValueError
    naming `name` when it holds none."""
    first = math.ceil(lo * 1e-3 / physics_dt - 1e-9)
    last = math.floor(hi * 1e-3 / physics_dt + 1e-9)
    if first > last:
        raise ValueError(f'{name}: [{lo:g}, {hi:g}] ms holds no whole physics step '
                         f'({physics_dt * 1e3:g} ms each)')
    return first, last


NUMERIC = tuple(f.name for f in fields(Realism) if f.name in REALISM_BOUNDS)


def check_ranges(ranges: Mapping[str, Any]) -> Dict[str, Tuple[float, float]]:
    """A randomised world's ranges, name -> [low, high] of a numeric realism parameter, each
    end within its bounds; ValueError naming the key of an unknown, empty or inverted one."""
    out = {}
    for name, r in ranges.items():
        if name not in REALISM_BOUNDS:
            raise ValueError(f'{name}: not a number to draw; numbers: {", ".join(NUMERIC)}')
        if not (isinstance(r, (list, tuple)) and len(r) == 2):
            raise ValueError(f'{name}: a range is [low, high], got {r!r}')
        lo, hi = r
        check_bounds(Realism(**{name: lo}), {name: REALISM_BOUNDS[name]})
        check_bounds(Realism(**{name: hi}), {name: REALISM_BOUNDS[name]})
        if not lo < hi:
            raise ValueError(f'{name}: the range [{lo:g}, {hi:g}] is '
                             f'{"empty" if lo == hi else "inverted"} (low < high; a fixed '
                             'value is a number)')
        out[name] = (float(lo), float(hi))
    return out


def draw_world(ranges: Mapping[str, Tuple[float, float]], seed: int,
               physics_dt: float) -> Dict[str, float]:
    """One world of the ranges for a run's seed: each value uniform in its range, in the
    order of the names (a latency: a whole number of physics steps, uniform over those in its
    range). The same seed, the same world: a run is reproduced from its config."""
    rng = np.random.default_rng([seed, WORLD_SALT])
    out = {}
    for name in sorted(ranges):
        lo, hi = ranges[name]
        if name in LATENCIES:
            first, last = latency_step_range(name, lo, hi, physics_dt)
            out[name] = int(rng.integers(first, last + 1)) * physics_dt * 1e3
        else:
            out[name] = float(rng.uniform(lo, hi))
    return out


def check_world(realism: Realism, ranges: Mapping[str, Tuple[float, float]],
                duration: float, physics_dt: float, robot: Any = None) -> None:
    """The constraints between a realism's values, at the worst of its ranges: a push and a
    failure within the run, latencies of whole physics steps, the servo model on the robot,
    a payload the legs can hold (robot.payload_limit). ValueError naming the key."""
    lo, hi = ({k: ranges[k][end] if k in ranges else getattr(realism, k)
               for k in REALISM_BOUNDS} for end in (0, 1))
    realism.validate().latency_steps(physics_dt)
    for k in LATENCIES:
        if k in ranges:
            latency_step_range(k, *ranges[k], physics_dt)
    if hi['push_force_n'] and hi['push_time'] + hi['push_duration'] > duration:
        raise ValueError(f'push_time: the push ({hi["push_time"]:g} s + '
                         f'{hi["push_duration"]:g} s) ends after the run ({duration:g} s)')
    if hi['push_force_n'] and lo['push_duration'] < physics_dt:
        raise ValueError(f'push_duration: a push of {hi["push_force_n"]:g} N for '
                         f'{lo["push_duration"]:g} s pushes nothing (at least one physics '
                         f'step: {physics_dt:g} s)')
    if realism.leg_failure != 'none' and hi['failure_time'] >= duration:
        raise ValueError(f'failure_time: {hi["failure_time"]:g} s is not within the run '
                         f'({duration:g} s)')
    robot = robot or load_robot()
    servo = robot.servo_model(realism.servo)
    heaviest = robot.payload_limit(servo, 0.0) / robot.total_mass
    if hi['mass_scale'] > heaviest:
        raise ValueError(f'mass_scale: {hi["mass_scale"]:g} makes the robot heavier than its '
                         f'legs can hold on a tripod with the {realism.servo} servo (at most '
                         f'{heaviest:.2f} at its {servo.torque_limit:g} N m)')
    limit = robot.payload_limit(servo, hi['mass_scale'])
    if hi['payload_kg'] > limit:
        raise ValueError(f'payload_kg: {hi["payload_kg"]:g} kg is more than the legs can hold '
                         f'on a tripod with the {realism.servo} servo ({limit:.2f} kg at its '
                         f'{servo.torque_limit:g} N m)')


class SensorModel:
    """The noise, bias and quantisation of Realism on each tick's snapshot."""

    def __init__(self, realism: Realism, seed: int, encoder_resolution: float = 0.0,
                 effort_resolution: float = 0.0,
                 estimator: Optional[FootForceEstimator] = None) -> None:
        """encoder_resolution: the servo model's, used when the realism sets none;
        effort_resolution: the servo model's reported torque step; estimator: the feet's
        forces from the reported joints (realism foot_force estimated), replacing the load
        cells' (and their torques, zero: a leg's three joints give a force, no moment)."""
        self.realism = r = realism.validate()
        self.resolution = r.encoder_resolution or encoder_resolution
        self.effort_resolution = effort_resolution
        self.estimator = estimator
        self.rng = np.random.default_rng(seed)
        self.force_bias = self.rng.normal(0.0, r.force_bias_n, (6, 3)) \
            if r.force_bias_n else np.zeros((6, 3))
        self.gyro_bias = self.rng.normal(0.0, r.gyro_bias, 3) if r.gyro_bias else np.zeros(3)
        self.accel_bias = self.rng.normal(0.0, r.accel_bias, 3) if r.accel_bias \
            else np.zeros(3)
        self.active = r.sensors or bool(self.resolution) or bool(effort_resolution) or \
            estimator is not None

    def apply(self, snapshot):
        """The snapshot as the sensors report it (the same object when all is off)."""
        r = self.realism
        if not self.active:
            return snapshot
        force = snapshot.foot_force + self.force_bias
        if r.force_noise_n:
            force = force + self.rng.normal(0.0, r.force_noise_n, force.shape)
        gyro, accel = snapshot.imu_gyro + self.gyro_bias, snapshot.imu_accel + self.accel_bias
        if r.gyro_noise:
            gyro = gyro + self.rng.normal(0.0, r.gyro_noise, 3)
        if r.accel_noise:
            accel = accel + self.rng.normal(0.0, r.accel_noise, 3)
        position, effort, torque = snapshot.position, snapshot.effort, snapshot.foot_torque
        if self.resolution:
            position = np.round(position / self.resolution) * self.resolution
        if self.effort_resolution:
            effort = np.round(effort / self.effort_resolution) * self.effort_resolution
        if self.estimator is not None:
            force = self.estimator.update(snapshot.time, position, snapshot.velocity, effort,
                                          snapshot.imu_quat)
            torque = np.zeros_like(torque)
        return replace(snapshot, foot_force=force, foot_torque=torque, imu_gyro=gyro,
                       imu_accel=accel, position=position, effort=effort)
