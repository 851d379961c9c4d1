# Simulator-only: the mechanical work the 18 joints' servos did over the physics steps of the
# last control period (t_{k-1}, t_k], published by the sim bridge on /sim/joint_work with the
# tick t_k: per step, each actuator's force (torque, N m) times its joint's velocity (rad/s),
# times the step (s), summed. A measure of effort (cost of transport), not of the robot
# interface: a real robot's servos report currents, not this.

# stamp: the tick's time (t_k); frame_id: empty.
std_msgs/Header header

# Sum over the steps and joints of max(torque x velocity, 0) x dt (J): the work the servos
# put in (what a motor that cannot recover energy spends).
float64 positive_work

# Sum over the steps and joints of |torque x velocity| x dt (J).
float64 absolute_work
