# Servo map of a Trossen PhantomX AX Mark II/III: 18 AX-12A on Protocol 1.0 at 1 Mbps, no
# foot sensors (the feet's forces estimated from the servos' loads), no IMU (the stock kit:
# an ArbotiX-M or a USB2AX / U2D2 adapter, no sensor board). Ids as Trossen's assembly
# guide numbers them: right legs odd, left even; front legs 1-6, rear 7-12, middle 13-18;
# coxa, femur, tibia in turn. `hexapod robot scan` and `hexapod robot calibrate`
# (docs/hardware.md) confirm them on a robot: directions and offsets here match the
# emulator (the joint angle at the servo's centre, 512, as in servos.yaml).
robot: phantomx          # the robot file it drives (hexapod_description data/phantomx.yaml)
protocol: 1.0
model: ax12a             # control table, 10-bit position over 300 deg (models.py)
baudrate: 1000000
stall_torque: 1.5        # N m at 100 % present load [e-Manual AX-12A: stall torque at 12 V]
capabilities:
  foot_force: none       # no load cells. `estimated`: the driver publishes each foot's force
                         # from the servos' present load through the leg's Jacobian
                         # (hexapod_description.leg_statics), and the reflexes may run on it;
                         # read once a tick it reads a touchdown in half of a swing's ticks
                         # (docs/hardware.md), so the stock config leaves it none
  imu: false             # no IMU: no posture control, no tip-over guard
  effort: measured       # present load, 10 bits + direction, about 0.1 % a unit
  position: measured
  body_pose: false
joints:
  lf_tc: {id: 2, direction: 1, offset: 0.0}
  lf_ctr: {id: 4, direction: 1, offset: 0.0}
  lf_fti: {id: 6, direction: 1, offset: -1.5708}
  lm_tc: {id: 14, direction: 1, offset: 0.0}
  lm_ctr: {id: 16, direction: 1, offset: 0.0}
  lm_fti: {id: 18, direction: 1, offset: -1.5708}
  lr_tc: {id: 8, direction: 1, offset: 0.0}
  lr_ctr: {id: 10, direction: 1, offset: 0.0}
  lr_fti: {id: 12, direction: 1, offset: -1.5708}
  rf_tc: {id: 1, direction: 1, offset: 0.0}
  rf_ctr: {id: 3, direction: 1, offset: 0.0}
  rf_fti: {id: 5, direction: 1, offset: -1.5708}
  rm_tc: {id: 13, direction: 1, offset: 0.0}
  rm_ctr: {id: 15, direction: 1, offset: 0.0}
  rm_fti: {id: 17, direction: 1, offset: -1.5708}
  rr_tc: {id: 7, direction: 1, offset: 0.0}
  rr_ctr: {id: 9, direction: 1, offset: 0.0}
  rr_fti: {id: 11, direction: 1, offset: -1.5708}
