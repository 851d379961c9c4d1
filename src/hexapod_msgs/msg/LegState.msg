# State of one leg controller after executing a tick (the paper's low-level layer), published on
# /legs/<leg>/state once per tick. Units SI, positions in base_link.

uint8 SWING=0
uint8 STANCE=1

# stamp: the tick's time t_k it answers; frame_id: base_link.
std_msgs/Header header

# Leg name: one of lf lm lr rf rm rr.
string leg

# Phase the planner asked for (LegTarget.phase) and the phase actually executed: a swing
# ended early by contact is executed as STANCE.
uint8 planned_phase
uint8 phase

# Foot in contact with the ground according to the contact detector.
bool contact

# Measured normal load on the foot (N), positive when the foot presses on the ground.
float64 normal_force

# True from the tick a swing was ended early by contact until the end of that planned swing.
bool early_touchdown

# True on the tick the early touchdown was detected.
bool touchdown_event

# Impedance offset of the foot along z (m), the z of eq. (6), added to the commanded foot.
float64 impedance_offset

# Offset of the commanded foot from the planner's nominal foot (m), reactive part only
# (touchdown latch), without the impedance offset.
geometry_msgs/Vector3 reactive_offset

# Foot position sent to inverse kinematics (m, base_link).
geometry_msgs/Point commanded_foot_position

# Joint targets sent on /joint_commands for tc, ctr, fti (rad).
float64[3] joint_targets

# False when the commanded foot was outside the leg's workspace and the nearest reachable
# point was used instead.
bool ik_reachable

# True when the inputs for this tick (target, wrench) did not arrive in time and the leg
# held its last command.
bool inputs_missing
