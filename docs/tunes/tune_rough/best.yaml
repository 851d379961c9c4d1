name: tune_rough_best
scene: rough:difficulty=0.5,on=1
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
  step_height: 0.04859376736908296
  stroke: 0.015
  start_time: 0.5
legs:
  adaptive: true
  omega_n: 193.80240157492784
  zeta: 0.5190940330094163
  force_threshold: 0.8951490254282075
  min_swing_progress: 0.09453655757106123
bridge: {}
dynamixel: {}
description: 'case4 tuned by the study tune_rough on rough:difficulty=0.5,on=1 (trial
  38, score 1.855 over seeds [0, 1, 2]): legs.omega_n 193.802, legs.zeta 0.519094,
  legs.force_threshold 0.895149, legs.min_swing_progress 0.0945366, gait.step_height
  0.0485938'
