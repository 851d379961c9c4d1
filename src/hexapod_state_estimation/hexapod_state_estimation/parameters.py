"""The state estimator's parameters (the experiment config's `estimator:` section) and their
bounds; no ROS, no filter (the experiment and its checks read this table without importing
the estimator's numerics). estimator_node declares exactly these; equations O1-O8 are in
estimator.py."""
from __future__ import annotations

from typing import Tuple

from hexapod_description.parameters import FORCE_THRESHOLD, Param

ATTITUDES = ('tilt', 'filter', 'imu')
ESTIMATOR_PARAMETERS: Tuple[Param, ...] = (
    Param('attitude', 'tilt', 'tilt: roll and pitch from the IMU\'s orientation, yaw from the '
          'gyro and the legs; filter: gyro + accelerometer + legs (O1-O6); imu: the IMU\'s own '
          'orientation', choices=ATTITUDES, read_only=True),
    FORCE_THRESHOLD,
    Param('hysteresis', 0.0, 'contact hysteresis (N), below force_threshold', (0.0, 1000.0)),
    Param('slip_tolerance', 0.004, 'change of a stance foot\'s place between two ticks (m) '
          'above which it slipped', (1e-4, 1.0)),
    Param('tilt_gain', 1.0, 'k_a of O4: the accelerometer\'s pull on roll and pitch (1/s)',
          (0.0, 100.0)),
    Param('leg_rate_gain', 0.05, 'k_l of O4: the legs\' share of the angular rate', (0.0, 1.0)),
    Param('bias_gain', 0.3, 'k_b of O5 walking: the gyro bias estimate\'s rate (1/s)',
          (0.0, 100.0)),
    Param('bias_gate', 0.05, 'O5 learns only a difference of the legs\' and the gyro\'s '
          'rates below this (rad/s), and the bias stays within it: more is a sliding stance '
          '(a turn in place), not a bias', (1e-4, 10.0)),
    Param('still_bias_gain', 2.0, 'k_b of O5 standing still (six feet down, none moving; '
          'then k_l = 1)', (0.0, 100.0)),
    Param('bias_prior', 0.0, 'O5b: the gyro bias\'s prior standard deviation (rad/s) an '
          'unknown bias is learnt from at the start (0: k_b alone)', (0.0, 10.0),
          read_only=True),
    Param('leg_rate_noise', 0.002, 'O5b: a tick\'s legs-less-gyro rate difference\'s '
          'standard deviation (rad/s)', (1e-6, 10.0), read_only=True),
    Param('accel_gate', 2.0, 'the accelerometer corrects the tilt when | |a| - g | is below '
          'this (m/s^2)', (0.0, 100.0)),
    Param('accel_prediction', False, 'O7 with the accelerometer (false: a constant velocity, '
          'a_w = 0): a 20 Hz sample of an impact is not the tick\'s mean', read_only=True),
    Param('accel_std', 2.0, 'sigma_a of O7: white acceleration noise (m/s^2), what a 20 Hz '
          'sample of a walking torso misses included', (1e-3, 1000.0)),
    Param('leg_velocity_std', 0.01, 'sigma_v of O8 for one foot (m/s)', (1e-5, 10.0)),
    Param('innovation_gate', 16.3, 'O8: refuse an update above this chi^2 (3 dof; 16.3: '
          'p = 0.001)', (1.0, 1e9)),
    Param('tilt_std', 0.01, 'roll and pitch standard deviation (rad)', (1e-6, 1.0)),
    Param('yaw_drift', 0.002, 'yaw random walk (rad / sqrt(s))', (0.0, 1.0)),
    Param('gyro_std', 0.01, 'angular rate standard deviation (rad/s)', (1e-6, 10.0)),
)
