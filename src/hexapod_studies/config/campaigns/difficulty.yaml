# At what difficulty does each controller start to fall? Four terrain families at four
# difficulties each (rough and random blocks 0.02-0.05 m high, slopes 7-20 deg up, stairs
# 0.02-0.05 m rise: scenes.DIFFICULTY), 5 seeds, the non-adaptive case 1, case 4 and case 4 with
# posture control (case4_posture, beyond the paper), 20 Hz.
# The report's "Falls against difficulty" table and plot give falls / runs per difficulty.
name: difficulty
description: "Rough, blocks, slope up and stairs up at difficulty 0.25-1.0 x 5 seeds, case 1, case 4 and case 4 with posture control, 30 s at 20 Hz."
duration: 30.0
seeds: 5
families:
  - rough:difficulty=0.25
  - rough:difficulty=0.5
  - rough:difficulty=0.75
  - rough:difficulty=1.0
  - blocks:difficulty=0.25
  - blocks:difficulty=0.5
  - blocks:difficulty=0.75
  - blocks:difficulty=1.0
  - slope:direction=0,difficulty=0.25
  - slope:direction=0,difficulty=0.5
  - slope:direction=0,difficulty=0.75
  - slope:direction=0,difficulty=1.0
  - stairs:direction=0,difficulty=0.25
  - stairs:direction=0,difficulty=0.5
  - stairs:direction=0,difficulty=0.75
  - stairs:direction=0,difficulty=1.0
cases: [case1, case4, case4_posture]
rates: [20.0]
