# Ripple gait: three pairs swing in turn; stance 0 = 2 x swing_period.
gait_planner:
  ros__parameters:
    gait: ripple
    swing_period: 1.0
    stance_period: 0.0
    step_height: 0.06
    stroke: 0.015
    start_time: 0.5
