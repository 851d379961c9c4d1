# The paper's claims on ground it never saw (its future work: more unstructured ground,
# slopes): four terrain families at a middle difficulty, ten seeds each (random terrain, or
# where the feet meet the edges), the five Table 1 cases, at the paper's 20 Hz and at 100 Hz.
name: beyond_paper
description: "Four terrain families x 10 seeds x Table 1's five cases x 20 and 100 Hz, 30 s each."
duration: 30.0
seeds: 10
families:
  - rough:difficulty=0.5
  - blocks:difficulty=0.5
  - slope:direction=0,difficulty=0.5
  - stairs:direction=0,difficulty=0.5
cases: [case1, case2, case3, case4, case5]
rates: [20.0, 100.0]
