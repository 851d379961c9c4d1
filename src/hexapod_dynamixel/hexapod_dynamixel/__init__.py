"""Real-robot driver for the hexapod: Dynamixel Protocol 2.0 servos + a foot-force/IMU board."""
