# The paper's Table 1, case 3 (adaptive), on its block scene (Sect. 4, Fig. 3).
name: case3
description: "Table 1 case 3: adaptive true, omega_n 240.0, zeta 0.85"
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
  omega_n: 240.0
  zeta: 0.85
  force_threshold: 1.0
record:
  topics: all
