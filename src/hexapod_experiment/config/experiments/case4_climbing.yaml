# case4_reflexes walking high, for ground with obstacles taller than the torso's clearance
# (docs/studies/frontier.md): the torso held 3 cm above its standing clearance (posture
# height_offset), 8 cm swings, and stride adaptation online (hexapod_gait_planner/adaptation.py:
# every swing raised by up to 1.5 cm as the feet feel the relief). The obstacles that ended
# case4_reflexes's walks stood between its legs, touched by no foot: only a higher torso
# clears them.
name: case4_climbing
description: "case4_reflexes walking high: torso +3 cm, 8 cm swings, stride adaptation"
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
  step_height: 0.08
  stroke: 0.015
  start_time: 0.5
legs:
  adaptive: true
  omega_n: 300.0
  zeta: 0.7
  force_threshold: 1.0
  elevator_height: 0.05
  elevator_force: 1.5
  ground_search_depth: 0.05
  ground_search_speed: 0.05
record:
  topics: all
posture:
  posture_control: true
  height_offset: 0.03
  stride_adaptation: true
  step_height_gain: 1.0
  max_step_rise: 0.015
  relief_memory: 30.0
