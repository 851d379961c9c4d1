# The reflexes beyond the paper where the frontier campaign's case4_posture fell, each alone
# and both (case4_reflexes: the elevator reflex, hexapod_leg_controller/elevator.py, and the
# ground search at a late touchdown): case4_posture on the obstacles and the stepping stones
# at difficulty 0.5, 0.75 and 1, 10 seeds; 30 s at 20 Hz.
name: frontier_reflexes
description: "case4_posture with no reflex, the elevator reflex (5 cm), the ground search (5 cm) and both (case4_reflexes) on obstacles and stepping stones at difficulty 0.5, 0.75, 1 x 10 seeds; 30 s at 20 Hz."
duration: 30.0
seeds: 10
families:
  - obstacles:difficulty=0.5
  - obstacles:difficulty=0.75
  - obstacles:difficulty=1.0
  - stones:difficulty=0.5
  - stones:difficulty=0.75
  - stones:difficulty=1.0
cases: [case4_posture]
rates: [20.0]
conditions:
  none: {}
  elevator: {legs: {elevator_height: 0.05, elevator_force: 1.5}}
  search: {legs: {ground_search_depth: 0.05, ground_search_speed: 0.05}}
  both: {legs: {elevator_height: 0.05, elevator_force: 1.5, ground_search_depth: 0.05,
                ground_search_speed: 0.05}}
