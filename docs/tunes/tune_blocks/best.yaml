name: tune_blocks_best
scene: blocks:difficulty=0.5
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
  step_height: 0.033551802909894346
  stroke: 0.015
  start_time: 0.5
legs:
  adaptive: true
  omega_n: 105.65642958286432
  zeta: 0.9346739037034852
  force_threshold: 1.9201114027348307
  min_swing_progress: 0.7404773106341289
bridge: {}
dynamixel: {}
description: 'case4 tuned by the study tune_blocks on blocks:difficulty=0.5 (trial
  2, score 1.124 over seeds [0, 1, 2]): legs.omega_n 105.656, legs.zeta 0.934674,
  legs.force_threshold 1.92011, legs.min_swing_progress 0.740477, gait.step_height
  0.0335518'
