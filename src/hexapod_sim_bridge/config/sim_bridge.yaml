# Default parameters of the MuJoCo bridge (ros2 run hexapod_sim_bridge sim_bridge
#   --ros-args --params-file <this file>)
sim_bridge:
  ros__parameters:
    scene: flat
    physics_dt: 0.001
    control_rate: 20.0
    mode: lockstep
    command_interpolation: hold
    lockstep_timeout: 1.0
    command_timeout: 0.5
    start_paused: false
    max_sim_time: 0.0
    publish_ground_truth: true
    stats_period: 1.0
