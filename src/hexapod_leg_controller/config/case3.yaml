# Table 1, case 3: adaptive.
# Applies to every leg controller (ros2 run hexapod_leg_controller leg_controller
#   --ros-args -p leg:=lf --params-file case3.yaml).
/**:
  ros__parameters:
    adaptive: true
    omega_n: 240.0
    zeta: 0.85
    virtual_mass: 0.4491     # M = 1.347 kg / 3 (Sect. 4)
    force_threshold: 1.0     # N (Sect. 4)
    hysteresis: 0.0
    min_swing_progress: 0.0
    ground_search_depth: 0.0
