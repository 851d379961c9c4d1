name: tune_blocks_across_best
scene: blocks:difficulty=0.5,on=1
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
  step_height: 0.04416121885828086
  stroke: 0.015
  start_time: 0.5
legs:
  adaptive: true
  omega_n: 109.36567358849923
  zeta: 1.0456222879601382
  force_threshold: 0.7800145793493198
  min_swing_progress: 0.5122830979468498
bridge: {}
dynamixel: {}
description: 'case4 tuned by the study tune_blocks_across on blocks:difficulty=0.5,on=1
  (trial 17, score 0.66 over seeds [0, 1, 2]): legs.omega_n 109.366, legs.zeta 1.04562,
  legs.force_threshold 0.780015, legs.min_swing_progress 0.512283, gait.step_height
  0.0441612'
