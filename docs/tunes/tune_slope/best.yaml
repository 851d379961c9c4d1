name: tune_slope_best
scene: slope:direction=0,difficulty=0.5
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
  step_height: 0.030088473844027016
  stroke: 0.015
  start_time: 0.5
legs:
  adaptive: true
  omega_n: 76.13264764065855
  zeta: 1.0573604400998424
  force_threshold: 0.8993430706805503
  min_swing_progress: 0.7063982579573412
bridge: {}
dynamixel: {}
description: 'case4 tuned by the study tune_slope on slope:direction=0,difficulty=0.5
  (trial 30, score 0.9605 over seeds [0, 1, 2]): legs.omega_n 76.1326, legs.zeta 1.05736,
  legs.force_threshold 0.899343, legs.min_swing_progress 0.706398, gait.step_height
  0.0300885'
