"""The hexapod of the paper as data and code: parameters, MJCF/URDF, scenes, kinematics."""
