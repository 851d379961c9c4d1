# The paper's Table 1 on its block scene (Sect. 4, Fig. 3): the five cases, 30 s, 20 Hz.
# The scene and lockstep runs are deterministic: one run per case, so the claims can only be
# "undecided" here (one pair); beyond_paper.yaml tests them on many terrains and seeds.
name: table1
description: "The paper's five configurations (Table 1) on its six blocks, 30 s at 20 Hz."
duration: 30.0
seeds: 1
families:
  - paper_blocks
cases: [case1, case2, case3, case4, case5]
rates: [20.0]
