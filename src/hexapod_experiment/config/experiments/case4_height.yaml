# Table 1's case 4 plus the height loop of posture control only (no IMU levelling: level_gain 0), the
# body held at its nominal clearance above the walk plane of the feet in contact (docs/posture.md).
name: case4_height
description: "case 4 (adaptive true, omega_n 300.0, zeta 0.7) plus the body height loop of posture control, without levelling"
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
  adaptive: true
  omega_n: 300.0
  zeta: 0.7
  force_threshold: 1.0
record:
  topics: all
posture:
  posture_control: true
  level_gain: 0.0
