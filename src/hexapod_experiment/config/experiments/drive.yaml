# Driven by its user (hexapod drive; docs/driving.md): on flat ground, in real time, lying
# first (it stands up), then stepping in place until /cmd_vel comes (stroke 0), with posture
# control so that /cmd_body_pose poses the body. Ctrl-C ends it, the bag kept. The simulated
# IMU reports its period's mean rates (realism.md: imu_filter), as a real one's filtered output
# does, so that the estimator's /odom follows the turns the user drives.
name: drive
scene: flat
mode: realtime
duration: 1800.0
start_pose: lying
driven: true
gait: {gait: tripod, stroke: 0.0, start_time: 0.5}
legs: {adaptive: true, omega_n: 300.0, zeta: 0.7}
posture: {posture_control: true}
realism: {imu_filter: mean}
