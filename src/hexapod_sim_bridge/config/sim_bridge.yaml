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
    # lockstep: the first tick waits until these are matched from the bridge's side
    wait_for_subscribers: 1           # /joint_states
    wait_for_wrench_subscribers: 0    # each /feet/<leg>/wrench
    wait_for_sensor_subscribers: 0    # /clock, /imu, /body/pose, /sim/feet
    wait_for_command_publishers: 0    # /joint_commands (6: the legs)
    duration: 0.0
    publish_ground_truth: true
    stats_period: 1.0
