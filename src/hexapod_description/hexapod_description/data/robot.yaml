# The hexapod of Coelho et al. (Sect. 2, Fig. 1): the single source of truth for the MJCF,
# the URDF and the kinematics. SI units, REP-103 axes (x forward, y left, z up), radians.
# Every number says where it comes from: [paper] or [assumption: why].

body:
  radius: 0.0799          # [paper] hexagonal body, radius of the vertices (m)
  thickness: 0.040        # [assumption: a two-plate hobby chassis with electronics] (m)
  mass: 0.537             # [assumption: total 1.347 minus 6 legs of 0.135 kg] (kg)
  # Leg mounts at the hexagon's vertices, 60 deg apart; the TC joint's zero points radially
  # outward. [assumption: regular hexagon, as "hexagonal-shaped body" of the paper]
  mount_angles:           # (deg) about z, from x forward
    lf: 30.0
    lm: 90.0
    lr: 150.0
    rf: -30.0
    rm: -90.0
    rr: -150.0
  mount_height: 0.0       # TC (and CTr) joint height in base_link (m) [assumption]

leg:
  coxa:
    length: 0.050         # [paper] l1 (m)
    radius: 0.012         # [assumption: link housing a servo] collision/inertia capsule (m)
    mass: 0.045           # [assumption: AX-12-class servo + bracket, ~55 g servo share] (kg)
  femur:
    length: 0.072         # [paper] l2 (m)
    radius: 0.012
    mass: 0.055           # [assumption: servo + bracket] (kg)
  tibia:
    length: 0.116         # [paper] l3, CTr-FTi ... FTi-foot-tip (m)
    radius: 0.008
    mass: 0.035           # [assumption: bracket + foot + load cell] (kg)
  # total per leg 0.135 kg; 6 legs + body = 1.347 kg [paper: overall mass 1.347 kg]

foot:
  # The foot tip (the point the kinematics place, l3 from the FTi joint) is the centre of a
  # sphere; the ground is touched foot.radius below it.
  radius: 0.010           # [assumption: rubber foot cap] (m)
  friction: [1.0, 0.02, 0.002]  # [assumption: rubber on wood] sliding, torsional, rolling
  # The force/torque sensor frame {leg}_foot sits at the foot tip, its z axis along the tibia
  # pointing from the tip to the FTi joint: a foot pressing on the ground reads force z > 0.

joints:
  # Limits in the paper's angle convention: tc = theta1 (eq. 1, about z, 0 radially
  # outward), ctr = theta2 (eq. 3, femur elevation, + lifts), fti = theta3 (eq. 4, 0 = tibia
  # in line with femur, - bends the tibia down). [assumption: AX-12 300 deg range, trimmed by
  # the brackets]
  tc:  {lower: -0.785, upper: 0.785}
  ctr: {lower: -1.745, upper: 1.745}
  fti: {lower: -2.618, upper: 0.349}

servo:
  # Position servo with a torque limit, a hobby-servo model (Dynamixel AX-12A/XL-430 class).
  kp: 30.0                # [assumption: stiff hobby servo: 1.5 N m at 0.05 rad error] (N m/rad)
  kv: 0.40                # [assumption: derivative action of the servo loop] (N m s / rad)
  torque_limit: 1.5       # [assumption: AX-12A stall torque 1.5 N m at 12 V]
  damping: 0.02           # [assumption: gear-train viscous friction] (N m s / rad)
  armature: 0.002         # [assumption: reflected rotor inertia through ~254:1 gears] (kg m^2)
  frictionloss: 0.01      # [assumption: gear-train Coulomb friction] (N m)
  # (no speed limit and an exact encoder: the ideal servo of Table 1)

servo_models:
  # Servos from published data, chosen per experiment (the sim bridge's `realism.servo`;
  # `ideal` is the servo above). The same keys, and: no_load_speed, the servo's speed at no
  # load (rad/s; its torque falls linearly from torque_limit at rest to 0 there, a DC motor's
  # line); resolution, its encoder's step (rad; the joint positions it reports are rounded);
  # effort_resolution, the step of the torque it reports (N m; present current or load).
  xm430_w350:
    # Dynamixel XM430-W350 (the Dynamixel driver's servo, hexapod_dynamixel).
    # [Menagerie op3]: MuJoCo Menagerie robotis_op3/op3.xml, the XM430-W350 servos of the
    # ROBOTIS OP3 identified (kp, damping, armature, frictionloss)
    kp: 21.1              # [Menagerie op3] (N m/rad)
    kv: 0.0               # [Menagerie op3: no derivative term; the damping below is it]
    torque_limit: 4.1     # [ROBOTIS e-Manual XM430-W350: stall torque 4.1 N m at 12 V]
    no_load_speed: 4.817  # [e-Manual: no-load speed 46 rpm at 12 V] (rad/s)
    damping: 1.084        # [Menagerie op3] (N m s/rad)
    armature: 0.045       # [Menagerie op3: reflected rotor inertia, 353.5:1 gears] (kg m^2)
    frictionloss: 0.03    # [Menagerie op3] (N m)
    resolution: 0.0015340 # [e-Manual: 4096 pulses a turn, 0.088 deg] (rad)
    effort_resolution: 0.00479  # [e-Manual: present current 2.69 mA a unit] x 1.78 N m/A
                          # [4.1 N m stall at 2.3 A] (N m)
  ax12a:
    # Dynamixel AX-12A (the class of servo robot.yaml's masses assume).
    kp: 30.0              # [assumption: the ideal servo's; no published gain (a compliance slope)]
    kv: 0.40              # [assumption: the ideal servo's]
    torque_limit: 1.5     # [ROBOTIS e-Manual AX-12A: stall torque 1.5 N m at 12 V]
    no_load_speed: 6.178  # [e-Manual: no-load speed 59 rpm at 12 V] (rad/s)
    damping: 0.02         # [assumption: the ideal servo's]
    armature: 0.023       # [assumption: the XM430's x (254 / 353.5)^2, its gear ratio's]
    frictionloss: 0.03    # [assumption: as the XM430, Menagerie op3]
    resolution: 0.0051132 # [e-Manual: 1024 steps over 300 deg, 0.29 deg] (rad)
    effort_resolution: 0.001466 # [e-Manual: present load about 0.1 % of the 1.5 N m stall
                          # torque a unit, 1023: 100 %] (N m)

standing:
  # Nominal foot-tip position relative to the TC joint of each leg, in the leg's mount frame
  # (x radially outward, z up): femur horizontal, tibia vertical. [assumption]
  foot_reach: 0.122       # horizontal distance TC -> foot tip (m) = l1 + l2
  foot_height: -0.116     # foot tip below the TC joint (m) = -l3

simulation:
  timestep: 0.001         # physics step (s) [assumption: stable for the servo model above]
  gravity: -9.81          # (m/s^2)
  # MuJoCo's guidance for legged robots: elliptic friction cones and impratio > 1 keep feet
  # from creeping under load; condim 3 (sliding friction) on feet. [MuJoCo docs, assumption]
  cone: elliptic
  impratio: 10
  foot_condim: 3
  # Contact stiffness: time constant 5 physics steps, critically damped; with the default
  # (0.02 s) a standing foot sinks 0.8 mm and the torso 1.1 mm. [assumption, measured]
  contact_solref: [0.005, 1.0]
  integrator: implicitfast
