name: tune_stairs_best
scene: stairs:direction=0,difficulty=0.5
duration: 20.0
seed: 100
driver: sim
mode: lockstep
control_rate: 20.0
physics_dt: 0.001
gait:
  gait: tripod
  swing_period: 1.0
  stance_period: 1.0
  step_height: 0.03816767973361691
  stroke: 0.015
  start_time: 0.5
legs:
  adaptive: true
  omega_n: 193.17800425221463
  zeta: 1.350391496997654
  force_threshold: 1.6403708946753337
  min_swing_progress: 0.6248541498822905
bridge: {}
dynamixel: {}
description: 'case4 tuned by the study tune_stairs on stairs:direction=0,difficulty=0.5
  (trial 31, score -0.1478 over seeds [0, 1, 2]): legs.omega_n 193.178, legs.zeta
  1.35039, legs.force_threshold 1.64037, legs.min_swing_progress 0.624854, gait.step_height
  0.0381677'
