# case4_posture plus the reflexes beyond the paper's early touchdown (docs/studies/frontier.md):
# the elevator reflex (a swing foot pushed back by an obstacle's side lifts 5 cm higher and
# goes on: hexapod_leg_controller/elevator.py) and the ground search at a late touchdown (a
# stance foot that finds no ground goes on down, up to 5 cm, at 5 cm/s).
name: case4_reflexes
description: "case4_posture plus the elevator reflex (5 cm) and the ground search (5 cm)"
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
