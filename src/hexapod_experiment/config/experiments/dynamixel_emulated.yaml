# The real-robot driver (Dynamixel servos + sensor board) on the MuJoCo-backed hardware
# emulator: the same graph walks the simulated robot through the real wire protocols.
# For a robot: remove emulate and set the ports.
name: dynamixel_emulated
scene: flat
duration: 10.0
driver: dynamixel
mode: realtime
control_rate: 20.0
dynamixel: {emulate: true}
gait: {gait: tripod, start_time: 0.5}
legs: {adaptive: true, omega_n: 300.0, zeta: 0.7}
