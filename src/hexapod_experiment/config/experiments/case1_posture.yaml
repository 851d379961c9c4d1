# Table 1's case 1 plus body posture control (beyond the paper: docs/posture.md): the body held at
# its nominal clearance above the walk plane of the feet in contact, and levelled from /imu.
name: case1_posture
description: "case 1 (adaptive false, omega_n 300.0, zeta 0.7) plus posture control"
scene: paper_blocks
duration: 30.0
seed: 0
driver: sim
mode: lockstep
control_rate: 20.0
physics_dt: 0.001
gait:
  gait: tripod
  swing_period: 1.0
  stance_period: 1.0
  step_height: 0.06
  stroke: 0.015
  start_time: 0.5
legs:
  adaptive: false
  omega_n: 300.0
  zeta: 0.7
  force_threshold: 1.0
record:
  topics: all
posture:
  posture_control: true
