"""Real-robot driver of the robot interface over 18 Hiwonder LX-16A bus servos (no MuJoCo:
the emulator is hexapod_dynamixel_emulator.lx16a)."""
