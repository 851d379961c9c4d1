name: tune_blocks_best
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
  step_height: 0.03744528546539995
  stroke: 0.015
  start_time: 0.5
legs:
  adaptive: true
  omega_n: 67.49316576771248
  zeta: 1.315453783764726
  force_threshold: 1.066474569812792
  min_swing_progress: 0.3744007674443508
bridge: {}
dynamixel: {}
description: 'case4 tuned by the study tune_blocks on blocks:difficulty=0.5,on=1 (trial
  36, score 0.1119 over seeds [0, 1, 2]): legs.omega_n 67.4932, legs.zeta 1.31545,
  legs.force_threshold 1.06647, legs.min_swing_progress 0.374401, gait.step_height
  0.0374453'
