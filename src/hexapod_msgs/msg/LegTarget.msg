# Target for one leg for one control tick, sent by the gait planner (the paper's high-level
# layer, Sect. 3, Fig. 2) on /legs/<leg>/target. It carries everything the leg controller needs
# to execute the tick: the nominal foot position and the phase it belongs to, plus the gait
# parameters the reactive behaviour uses. Units SI, frame base_link (REP-103: x fwd, y left, z up).

uint8 SWING=0
uint8 STANCE=1

# stamp: the tick's time t_k (sim time in lockstep); frame_id: base_link.
std_msgs/Header header

# Leg name: one of lf lm lr rf rm rr.
string leg

# Planned phase for this tick: SWING or STANCE.
uint8 phase

# Progress within the current phase, 0 at its start and 1 at its end.
float64 phase_progress

# Counts the leg's phases since the gait started; changes exactly when a new phase begins.
uint32 phase_index

# Duration of the current phase T (s): the swing or stance period of the gait.
float64 phase_duration

# Nominal foot-tip position for this tick, in base_link (m): the Bezier swing point or the
# linear stance point of eq. (5).
geometry_msgs/Point foot_position

# Nominal foot-tip position at the end of the current phase (touchdown point of a swing,
# lift-off point of a stance), in base_link (m).
geometry_msgs/Point phase_end_position

# Foot velocity in base_link during stance (m/s): -stroke / T along the walking direction.
# A leg that touched down early moves with it so that its foot does not slide.
geometry_msgs/Vector3 stance_velocity

# Apex height of the swing above the lift-off point (m); the paper uses 0.06.
float64 step_height

# Length of the step stroke along the walking direction (m); the paper uses 0.015.
float64 stroke
