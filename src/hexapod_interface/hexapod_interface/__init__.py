"""The robot interface of the hexapod graph (docs/robot_interface.md)."""
