"""A simulated robot less ideal than MuJoCo's (issue 24, first part): sensor noise and bias,
encoder quantisation, and a push on the torso; no ROS.

What a real robot's sensors add to the truth, per tick, seeded from the run's seed so that a
run stays bit-identical when repeated (MuJoCo has no sensor noise since 3.1.4; MuJoCo
Playground adds it to the observations the same way):

    F_meas = F + b_F + n_F,   n_F ~ N(0, force_noise_n^2) per axis, b_F ~ N(0, force_bias_n^2)
                                                          drawn once per foot and axis
    w_meas = w + n_w,         n_w ~ N(0, gyro_noise^2)
    a_meas = a + n_a,         n_a ~ N(0, accel_noise^2)
    q_meas = r round(q / r),  r = encoder_resolution (0: off)

The IMU's orientation is left exact (the bridge reports the simulator's; a robot's estimator
is out of scope here). A push is a horizontal force on the torso, force_n along
direction_deg (0: +x world, 90: +y), from time for duration seconds. All zero (the default):
the ideal robot, nothing drawn, the paper's runs unchanged.
"""
from __future__ import annotations

from dataclasses import dataclass, replace
import math
from typing import Tuple

from hexapod_description.parameters import check_bounds
import numpy as np

# name: (range) of each parameter, the bridge's and the experiment's `realism:` section
REALISM_BOUNDS = dict(force_noise_n=(0.0, 100.0), force_bias_n=(0.0, 100.0),
                      gyro_noise=(0.0, 10.0), accel_noise=(0.0, 100.0),
                      encoder_resolution=(0.0, 0.1), push_time=(0.0, 86400.0),
                      push_force_n=(0.0, 500.0), push_duration=(0.0, 60.0),
                      push_direction_deg=(-360.0, 360.0))


@dataclass(frozen=True)
class Realism:
    force_noise_n: float = 0.0         # N, standard deviation
    force_bias_n: float = 0.0          # N, standard deviation of the per-foot bias
    gyro_noise: float = 0.0            # rad/s
    accel_noise: float = 0.0           # m/s^2
    encoder_resolution: float = 0.0    # rad
    push_time: float = 0.0             # s
    push_force_n: float = 0.0          # N
    push_duration: float = 0.0         # s
    push_direction_deg: float = 0.0    # deg, world

    def validate(self) -> 'Realism':
        return check_bounds(self, REALISM_BOUNDS)

    @property
    def sensors(self) -> bool:
        return any((self.force_noise_n, self.force_bias_n, self.gyro_noise,
                    self.accel_noise, self.encoder_resolution))

    def push_force(self, t: float) -> Tuple[float, float]:
        """The push's world force (x, y) at sim time t (zero outside it)."""
        if not (self.push_force_n and self.push_time <= t < self.push_time +
                self.push_duration):
            return 0.0, 0.0
        a = math.radians(self.push_direction_deg)
        return self.push_force_n * math.cos(a), self.push_force_n * math.sin(a)


class SensorModel:
    """The noise, bias and quantisation of Realism on each tick's snapshot."""

    def __init__(self, realism: Realism, seed: int) -> None:
        self.realism = realism.validate()
        self.rng = np.random.default_rng(seed)
        self.force_bias = self.rng.normal(0.0, realism.force_bias_n, (6, 3)) \
            if realism.force_bias_n else np.zeros((6, 3))

    def apply(self, snapshot):
        """The snapshot as the sensors report it (the same object when all is off)."""
        r = self.realism
        if not r.sensors:
            return snapshot
        force = snapshot.foot_force + self.force_bias
        if r.force_noise_n:
            force = force + self.rng.normal(0.0, r.force_noise_n, force.shape)
        gyro, accel = snapshot.imu_gyro, snapshot.imu_accel
        if r.gyro_noise:
            gyro = gyro + self.rng.normal(0.0, r.gyro_noise, 3)
        if r.accel_noise:
            accel = accel + self.rng.normal(0.0, r.accel_noise, 3)
        position = snapshot.position
        if r.encoder_resolution:
            position = np.round(position / r.encoder_resolution) * r.encoder_resolution
        return replace(snapshot, foot_force=force, imu_gyro=gyro, imu_accel=accel,
                       position=position)
