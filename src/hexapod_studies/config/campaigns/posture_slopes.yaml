# Posture control on slopes (issue 22.3; the paper's future work: "the torso posture control
# when the hexapod navigates across different slopes"): slopes of 10 and 15 deg up, down (from
# a plateau) and across (the lane's left half tilted sideways), 5 seeds, case 4 against case 4
# with the height loop only (case4_height) and with height and IMU levelling (case4_posture),
# 60 s climbs at 20 Hz.
name: posture_slopes
description: "Slopes of 10 and 15 deg up, down and across x 5 seeds, case 4 vs case 4 with height control vs with height control and levelling, 60 s at 20 Hz."
duration: 60.0
seeds: 5
families:
  - slope:direction=0,angle_deg=10
  - slope:direction=0,angle_deg=15
  - slope:direction=1,angle_deg=10
  - slope:direction=1,angle_deg=15
  - slope:direction=2,angle_deg=10
  - slope:direction=2,angle_deg=15
cases: [case4, case4_height, case4_posture]
rates: [20.0]
