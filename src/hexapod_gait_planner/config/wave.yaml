# Wave gait: one leg at a time; stance 0 = 5 x swing_period.
gait_planner:
  ros__parameters:
    gait: wave
    swing_period: 1.0
    stance_period: 0.0
    step_height: 0.06
    stroke: 0.015
    start_time: 0.5
