# Walking high where case4_reflexes still fell (docs/studies/frontier.md): case4_climbing (the
# reflexes, the torso 3 cm above its standing clearance, 8 cm swings, stride adaptation
# online: hexapod_gait_planner/adaptation.py) against case4_posture on every frontier family
# at difficulty 0.5, 0.75 and 1 (where case4_posture fell), 10 seeds; 30 s at 20 Hz.
name: frontier_climbing
description: "case4_posture and case4_climbing on stones, gaps, obstacles, steep slopes, ice and rough cells at difficulty 0.5, 0.75, 1 x 10 seeds; 30 s at 20 Hz."
duration: 30.0
seeds: 10
families:
  - stones:difficulty=0.5
  - stones:difficulty=0.75
  - stones:difficulty=1.0
  - gaps:difficulty=0.5
  - gaps:difficulty=0.75
  - gaps:difficulty=1.0
  - obstacles:difficulty=0.5
  - obstacles:difficulty=0.75
  - obstacles:difficulty=1.0
  - steep:difficulty=0.5
  - steep:difficulty=0.75
  - steep:difficulty=1.0
  - ice:difficulty=0.5
  - ice:difficulty=0.75
  - ice:difficulty=1.0
  - rough:on=1,difficulty=0.5
  - rough:on=1,difficulty=0.75
  - rough:on=1,difficulty=1.0
cases: [case4_posture, case4_climbing]
rates: [20.0]
