# Servo map of a hobby hexapod on 18 Hiwonder (LewanSoul) LX-16A bus servos: one half-duplex
# TTL bus at 115200 baud (a Hiwonder BusLinker / TTL debug board on USB, or a host UART with a
# half-duplex buffer), no foot sensors, no IMU. The servos report their position (0-1000 over
# 240 deg) and nothing of their load, so the joint states are measured and the effort is
# none. Ids 1-18 in the joints' order below (set each servo's with Hiwonder's tool or
# SERVO_ID_WRITE before assembly); directions and offsets are the emulator's until
# calibrated: `offset` is the joint angle (rad) at the servo's centre, 500 (docs/hardware.md,
# LX-16A robot).
robot: phantomx          # the robot file it drives: a PhantomX-sized hexapod, whose AX-12A
                         # (1.5 N m, 54.6 g) the LX-16A matches (17 kg cm = 1.67 N m at
                         # 7.4 V, 52 g); a robot file of your frame's geometry replaces it
baudrate: 115200
max_temperature: 80.0    # deg C: the driver goes safe (the servo's own limit is 85)
voltage_range: [6.0, 8.4]   # V: the LX-16A's specified supply
capabilities:
  foot_force: none       # no load cells, and no load reading to estimate a force from
  imu: false
  effort: none           # the LX-16A reports no load or current
  position: measured     # SERVO_POS_READ every tick: /joint_states are measured
  body_pose: false
joints:
  lf_tc: {id: 1, direction: 1, offset: 0.0}
  lf_ctr: {id: 2, direction: 1, offset: 0.0}
  lf_fti: {id: 3, direction: 1, offset: -1.5708}
  lm_tc: {id: 4, direction: 1, offset: 0.0}
  lm_ctr: {id: 5, direction: 1, offset: 0.0}
  lm_fti: {id: 6, direction: 1, offset: -1.5708}
  lr_tc: {id: 7, direction: 1, offset: 0.0}
  lr_ctr: {id: 8, direction: 1, offset: 0.0}
  lr_fti: {id: 9, direction: 1, offset: -1.5708}
  rf_tc: {id: 10, direction: 1, offset: 0.0}
  rf_ctr: {id: 11, direction: 1, offset: 0.0}
  rf_fti: {id: 12, direction: 1, offset: -1.5708}
  rm_tc: {id: 13, direction: 1, offset: 0.0}
  rm_ctr: {id: 14, direction: 1, offset: 0.0}
  rm_fti: {id: 15, direction: 1, offset: -1.5708}
  rr_tc: {id: 16, direction: 1, offset: 0.0}
  rr_ctr: {id: 17, direction: 1, offset: 0.0}
  rr_fti: {id: 18, direction: 1, offset: -1.5708}
