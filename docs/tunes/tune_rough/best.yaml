name: tune_rough_best
scene: rough:difficulty=0.5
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
  step_height: 0.04119833508129957
  stroke: 0.015
  start_time: 0.5
legs:
  adaptive: true
  omega_n: 87.09751440419964
  zeta: 1.3797846251973263
  force_threshold: 2.4193308557731568
  min_swing_progress: 0.5190715456379063
bridge: {}
dynamixel: {}
description: 'case4 tuned by the study tune_rough on rough:difficulty=0.5 (trial 29,
  score 2.088 over seeds [0, 1, 2]): legs.omega_n 87.0975, legs.zeta 1.37978, legs.force_threshold
  2.41933, legs.min_swing_progress 0.519072, gait.step_height 0.0411983'
