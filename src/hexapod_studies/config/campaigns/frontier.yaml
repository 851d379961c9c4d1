# Where does the best controller fall? case4_posture (case 4 with posture control and the
# tip-over guard) on the frontier families (hexapod_description/scenes.py FRONTIER: stepping
# stones, trenches, obstacles taller than the step height, slopes of 15-35 deg stood on, ice)
# and rough cells stood on, each at difficulty 0 to 1, 10 seeds; 30 s at 20 Hz.
name: frontier
description: "case4_posture on stones, gaps, obstacles, steep slopes, ice and rough cells (started on) at difficulty 0, 0.25, 0.5, 0.75, 1 x 10 seeds; 30 s at 20 Hz."
duration: 30.0
seeds: 10
families:
  - stones:difficulty=0.0
  - stones:difficulty=0.25
  - stones:difficulty=0.5
  - stones:difficulty=0.75
  - stones:difficulty=1.0
  - gaps:difficulty=0.0
  - gaps:difficulty=0.25
  - gaps:difficulty=0.5
  - gaps:difficulty=0.75
  - gaps:difficulty=1.0
  - obstacles:difficulty=0.0
  - obstacles:difficulty=0.25
  - obstacles:difficulty=0.5
  - obstacles:difficulty=0.75
  - obstacles:difficulty=1.0
  - steep:difficulty=0.0
  - steep:difficulty=0.25
  - steep:difficulty=0.5
  - steep:difficulty=0.75
  - steep:difficulty=1.0
  - ice:difficulty=0.0
  - ice:difficulty=0.25
  - ice:difficulty=0.5
  - ice:difficulty=0.75
  - ice:difficulty=1.0
  - rough:on=1,difficulty=0.0
  - rough:on=1,difficulty=0.25
  - rough:on=1,difficulty=0.5
  - rough:on=1,difficulty=0.75
  - rough:on=1,difficulty=1.0
cases: [case4, case4_posture]
rates: [20.0]
