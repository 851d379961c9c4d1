name: tune_slope_best
scene: slope:direction=0,difficulty=0.5,on=1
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
  step_height: 0.030013397361203044
  stroke: 0.015
  start_time: 0.5
legs:
  adaptive: true
  omega_n: 281.28046347148694
  zeta: 1.39505176610791
  force_threshold: 1.9228284441382248
  min_swing_progress: 0.39257593427281845
bridge: {}
dynamixel: {}
description: 'case4 tuned by the study tune_slope on slope:direction=0,difficulty=0.5,on=1
  (trial 26, score -0.6599 over seeds [0, 1, 2]): legs.omega_n 281.28, legs.zeta 1.39505,
  legs.force_threshold 1.92283, legs.min_swing_progress 0.392576, gait.step_height
  0.0300134'
