"""The robot model and its transforms for RViz and Foxglove (robot_state_publisher's job)."""
