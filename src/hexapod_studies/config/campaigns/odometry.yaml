# How far the leg-inertial odometry (/odom, hexapod_state_estimation) drifts from the ground
# truth (issue 31.2): case 4 on flat ground and three terrain families at a middle difficulty,
# ten seeds each, ideal and with a robot's sensors (0.3 N of force noise on every foot axis; a
# MEMS gyro's 0.005 rad/s of noise and bias, an accelerometer's 0.05 m/s^2 of each), with
# the simulated IMU's point sample (the default) and with its period's mean.
name: odometry
description: "Odometry drift: case 4 on flat, blocks, rough and stairs (difficulty 0.5) x 10 seeds, ideal and with force and IMU noise and bias, the IMU point-sampled or its period's mean; 30 s at 20 Hz."
duration: 30.0
seeds: 10
families:
  - flat
  - blocks:difficulty=0.5
  - rough:difficulty=0.5
  - stairs:direction=0,difficulty=0.5
cases: [case4]
rates: [20.0]
conditions:
  ideal: {}
  sensor_noise: {realism: {force_noise_n: 0.3, gyro_noise: 0.005, gyro_bias: 0.005, accel_noise: 0.05, accel_bias: 0.05}}
  # the IMU as a real one reports at 20 Hz: its control period's mean rates (realism.md)
  ideal_imu_mean: {realism: {imu_filter: mean}}
  sensor_noise_imu_mean: {realism: {imu_filter: mean, force_noise_n: 0.3, gyro_noise: 0.005, gyro_bias: 0.005, accel_noise: 0.05, accel_bias: 0.05}}
  # a datasheet MEMS IMU (MPU-6050: gyro 0.005 deg/s/sqrt(Hz), accelerometer 400 ug/sqrt(Hz)),
  # its noise as the mean over a 20 Hz period (density / sqrt(2 T)); the bias as above
  mems_imu_mean: {realism: {imu_filter: mean, force_noise_n: 0.3, gyro_noise: 0.0003, gyro_bias: 0.005, accel_noise: 0.012, accel_bias: 0.05}}
  # the same IMU, its unknown bias learnt from a prior (estimator bias_prior, O5b)
  mems_imu_mean_prior: {realism: {imu_filter: mean, force_noise_n: 0.3, gyro_noise: 0.0003, gyro_bias: 0.005, accel_noise: 0.012, accel_bias: 0.05}, estimator: {bias_prior: 0.01}}
  sensor_noise_imu_mean_prior: {realism: {imu_filter: mean, force_noise_n: 0.3, gyro_noise: 0.005, gyro_bias: 0.005, accel_noise: 0.05, accel_bias: 0.05}, estimator: {bias_prior: 0.01}}
