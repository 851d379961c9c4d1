# Tune case 4's impedance, touchdown detection and step height on one terrain family:
# 40 trials of TPE on 3 training seeds at difficulty 0.25 and 0.75 (trained across
# difficulties: tune_blocks trains at 0.5 alone), the best validated against
# case 4 on 10 held-out seeds at difficulty 0.25, 0.5, 0.75 and 1 and at 20 and 100 Hz.
# Objective: roll and pitch RMS (deg), slippage (1 per 100 mm), cost of transport (1 per
# 20) and progress (-1 per 0.2 m: a walk that stalls is no cheaper walk), summed.
# The robot starts on the terrain (on=1: the measured window on the feature, not on
# the flat start).
name: tune_blocks_across
description: "Case 4 tuned across blocks:difficulty=0.25,on=1 and 0.75: omega_n 2-300 rad/s (log), zeta 0.3-1.5, force threshold 0.5-3 N, min swing progress 0-0.8, step height 0.03-0.08 m; 20 s at 20 Hz; validated at difficulty 0.25-1 and at 20 and 100 Hz."
base: case4
family: blocks:difficulty=0.5,on=1
duration: 20.0
rate: 20.0
training_seeds: [0, 1, 2]
held_out_seeds: [100, 101, 102, 103, 104, 105, 106, 107, 108, 109]
trials: 40
sampler: tpe
sampler_seed: 0
parameters:
  legs.omega_n: {low: 2.0, high: 300.0, log: true}
  legs.zeta: {low: 0.3, high: 1.5}
  legs.force_threshold: {low: 0.5, high: 3.0}
  legs.min_swing_progress: {low: 0.0, high: 0.8}
  gait.step_height: {low: 0.03, high: 0.08}
objective:
  roll_rms_deg: 1.0
  pitch_rms_deg: 1.0
  slippage_mm: 0.01
  cost_of_transport: 0.05
  progress: -5.0
training_families:
  - blocks:difficulty=0.25,on=1
  - blocks:difficulty=0.75,on=1
validation_families:
  - blocks:difficulty=0.25,on=1
  - blocks:difficulty=0.5,on=1
  - blocks:difficulty=0.75,on=1
  - blocks:difficulty=1.0,on=1
validation_rates: [20.0, 100.0]
