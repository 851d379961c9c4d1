# At what difficulty does each controller start to fall? Rough ground at four difficulties
# (cell heights 0.02 to 0.05 m), 5 seeds, the non-adaptive case 1 against case 4, 20 Hz.
# The report's per-terrain table counts the falls of each (difficulty, case).
name: difficulty_rough
description: "Rough ground at difficulty 0.25-1.0 x 5 seeds, case 1 vs case 4, 30 s at 20 Hz."
duration: 30.0
seeds: 5
families:
  - rough:difficulty=0.25
  - rough:difficulty=0.5
  - rough:difficulty=0.75
  - rough:difficulty=1.0
cases: [case1, case4]
rates: [20.0]
