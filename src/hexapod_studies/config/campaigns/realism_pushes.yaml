# Falls against the strength of a push on the torso: 0.1 s of 0-40 N, at a time (6-14 s) and
# in a direction (0-360 deg) drawn per seed (the two cases of a seed get the same push), on
# mildly rough ground, 10 seeds (issue 24.7). The report's "Falls per condition" table.
name: realism_pushes
description: "Falls of case 1 and case 4 against a 0.1 s push of 0, 15, 20, 25, 30, 40 N at a random time and direction, rough difficulty 0.25 x 10 seeds, 20 s at 20 Hz."
duration: 20.0
seeds: 10
families:
  - rough:difficulty=0.25
cases: [case1, case4]
rates: [20.0]
conditions:
  push_0: {}
  push_15: {realism: {push_force_n: 15.0, push_duration: 0.1, push_time: [6.0, 14.0], push_direction_deg: [0.0, 360.0]}}
  push_20: {realism: {push_force_n: 20.0, push_duration: 0.1, push_time: [6.0, 14.0], push_direction_deg: [0.0, 360.0]}}
  push_25: {realism: {push_force_n: 25.0, push_duration: 0.1, push_time: [6.0, 14.0], push_direction_deg: [0.0, 360.0]}}
  push_30: {realism: {push_force_n: 30.0, push_duration: 0.1, push_time: [6.0, 14.0], push_direction_deg: [0.0, 360.0]}}
  push_40: {realism: {push_force_n: 40.0, push_duration: 0.1, push_time: [6.0, 14.0], push_direction_deg: [0.0, 360.0]}}
