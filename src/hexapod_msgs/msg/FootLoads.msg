# Simulator-only: what each foot's load cell read over the physics steps of the last control
# period (t_{k-1}, t_k], published by the sim bridge on /sim/foot_loads with the tick t_k. A
# controller samples the load once per tick; this shows what happened in between: when the
# load first rose above the contact threshold, and how high it went. Not part of the robot
# interface. Arrays are indexed like `legs` (lf lm lr rf rm rr).

# stamp: the tick's time (t_k); frame_id: empty.
std_msgs/Header header

string[] legs

# The threshold the crossings are taken against (N): the legs' force_threshold.
float64 threshold

# Highest normal load (force.z of the foot sensor, + pressing) over the period's steps (N).
float64[] peak_load

# Sim time (s) of the first physics step in the period at which the load rose above the
# threshold from at or below it; NaN if it did not.
float64[] crossing_time
