# The paper's gait (Sect. 4): tripod, swing and stance 1 s, step height 0.06 m, stroke 0.015 m.
gait_planner:
  ros__parameters:
    gait: tripod
    swing_period: 1.0
    stance_period: 1.0
    step_height: 0.06
    stroke: 0.015
    start_time: 0.5
