# The 100 Hz half of beyond_paper (where 13 of 160 adaptive runs fell by sinking) for case 4,
# against case 4 with posture control (issue 22.1/22.3): four terrain families at difficulty
# 0.5, ten seeds, 30 s at 100 Hz.
name: posture_100hz
description: "beyond_paper's four terrains x 10 seeds at 100 Hz, case 4 vs case 4 with posture control, 30 s."
duration: 30.0
seeds: 10
families:
  - rough:difficulty=0.5
  - blocks:difficulty=0.5
  - slope:direction=0,difficulty=0.5
  - stairs:direction=0,difficulty=0.5
cases: [case4, case4_posture]
rates: [100.0]
