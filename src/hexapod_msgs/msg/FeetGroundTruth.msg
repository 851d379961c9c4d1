# Simulator-only ground truth for the six feet, published by the sim bridge on /sim/feet each
# control tick. Not part of the robot interface: a real driver does not publish it. Arrays are
# indexed like `legs` (lf lm lr rf rm rr).

# stamp: the tick's time; frame_id: world.
std_msgs/Header header

string[] legs

# Foot-tip (foot sphere centre) positions in world (m).
geometry_msgs/Point[] positions

# MuJoCo reports at least one contact between the foot and the terrain.
bool[] contact

# Sum of the normal forces of those contacts from MuJoCo's constraint solver (N).
float64[] normal_force
