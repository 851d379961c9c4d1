"""MuJoCo bridge: the robot interface over a simulation of the hexapod."""
