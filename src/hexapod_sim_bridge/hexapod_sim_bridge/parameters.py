"""The sim bridge's parameters an experiment config may set (its `bridge:` section) and their
bounds; no ROS. bridge_node declares exactly these (and its own wiring parameters)."""
from __future__ import annotations

from dataclasses import fields
from typing import Tuple

from hexapod_description.parameters import COMMAND_TIMEOUT, Param
from hexapod_description.robot import START_POSES

from .realism import Realism, REALISM_BOUNDS, REALISM_CHOICES

MODES = ('lockstep', 'realtime')         # lockstep: tick by tick; realtime: the wall clock
INTERPOLATIONS = ('hold', 'linear')    # how a tick's joint target is applied over the tick
PHYSICS_DT = Param('physics_dt', 0.001, 'MuJoCo time step (s)', (1e-5, 0.01), read_only=True)
BRIDGE_PARAMETERS: Tuple[Param, ...] = (
    Param('lockstep_timeout', 1.0, "wall seconds to wait for a tick's commands before "
          'advancing anyway (counted)', (1e-3, 3600.0)),
    COMMAND_TIMEOUT,
    Param('command_interpolation', 'hold', 'hold: a target applies for the whole tick; '
          'linear: ramps from the previous target', choices=INTERPOLATIONS, read_only=True),
    Param('publish_ground_truth', True, 'publish /sim/feet and /sim/foot_loads',
          read_only=True),
    Param('start_pose', 'standing', 'the robot at the start: standing on its feet, or lying '
          'on its belly (the planner then stands it up)', choices=tuple(START_POSES),
          read_only=True),
    Param('stats_period', 1.0, 'wall seconds between /diagnostics messages', (0.05, 3600.0),
          read_only=True),
)


_DOC = {
    'servo': 'the servo model (robot.yaml servo_models; ideal: the MJCF\'s, Table 1\'s)',
    'force_noise_n': 'foot force noise, standard deviation per axis (N)',
    'force_bias_n': 'foot force bias, standard deviation of each foot\'s (N)',
    'gyro_noise': 'IMU angular velocity noise, standard deviation (rad/s)',
    'gyro_bias': 'IMU angular velocity bias, standard deviation of the run\'s (rad/s)',
    'accel_noise': 'IMU acceleration noise, standard deviation (m/s^2)',
    'accel_bias': 'IMU acceleration bias, standard deviation of the run\'s (m/s^2)',
    'encoder_resolution': 'joint encoder resolution the positions are rounded to (rad; 0: '
                          'the servo model\'s)',
    'sensor_latency_ms': 'the sensors published at a tick are this much older (ms, whole '
                         'physics steps)',
    'command_latency_ms': 'a tick\'s commands reach the servos this much later (ms, whole '
                          'physics steps)',
    'push_time': 'a push on the torso: its start (s, sim time)',
    'push_force_n': 'a push on the torso: its horizontal force (N; 0 no push)',
    'push_duration': 'a push on the torso: how long (s)',
    'push_direction_deg': 'a push on the torso: its direction (deg, world; 0 +x, 90 +y)',
    'payload_kg': 'a payload on the torso, at its centre of mass (kg)',
    'mass_scale': 'every body of the robot, mass and inertia, scaled by this',
    'ground_friction': 'sliding friction of the feet on the ground (0: the scene\'s)',
    'leg_failure': 'a leg that fails: none, limp (torque off) or locked (holds where it was)',
    'failed_leg': 'the leg that fails',
    'failure_time': 'when the leg fails (s, sim time)',
    'imu_filter': 'a tick\'s gyro and accelerometer: sample (the last physics step\'s, Table '
                  '1\'s) or mean (of the control period\'s physics steps, as an IMU\'s '
                  'low-pass filter decimated to the control rate reports)',
    'effort_filter': 'a tick\'s servo torques (joint effort): sample (the last physics '
                     'step\'s, Table 1\'s) or mean (of the control period\'s steps, a '
                     'filtered present load or current)',
    'foot_force': 'what /feet/<leg>/wrench carries: load_cell (the foot sensors, Table 1\'s) '
                  'or estimated (from the servos\' torques through each leg\'s Jacobian, '
                  'hexapod_description.leg_statics, as on a robot without load cells)',
}
# the experiment config's `realism:` section (realism.py); the ideal robot by default
REALISM_PARAMETERS: Tuple[Param, ...] = tuple(
    Param(f.name, getattr(Realism(), f.name), _DOC[f.name], REALISM_BOUNDS.get(f.name),
          REALISM_CHOICES.get(f.name, ()), read_only=True) for f in fields(Realism))
REALISM_SEED = Param('realism_seed', 0, 'seed of the sensor noise and bias (the run\'s seed)',
                     (0, 2 ** 63 - 1), read_only=True)
