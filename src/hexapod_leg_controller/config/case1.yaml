# Table 1, case 1: non-adaptive: no contact reaction, no impedance (omega_n, zeta unused).
# Applies to every leg controller (ros2 run hexapod_leg_controller leg_controller
#   --ros-args -p leg:=lf --params-file case1.yaml).
/**:
  ros__parameters:
    adaptive: false
    omega_n: 300.0
    zeta: 0.7
    virtual_mass: 0.4491     # M = 1.347 kg / 3 (Sect. 4)
    force_threshold: 1.0     # N (Sect. 4)
    hysteresis: 0.0
    min_swing_progress: 0.0
    ground_search_depth: 0.0
