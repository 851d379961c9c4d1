# Touchdown without foot sensors: the paper's claims (case 1 against case 4) with each foot's
# force estimated from its leg's servo torques (realism foot_force estimated:
# hexapod_description/leg_statics.py) against the same servo model with load cells, for the
# XM430-W350 and AX-12A models, on rough cells and random blocks (difficulty 0.5), 10 seeds.
# The torque is the period's mean (effort_filter mean) in every condition, so that a pair of
# conditions differs in the foot force only; one more condition reads the XM430's torque as a
# point sample at the tick (what a 20 Hz read of an unfiltered register gives), and one
# raises the touchdown threshold to 2 N for the estimate.
name: contact_estimate
description: "Case 1 against case 4 on rough and random blocks (difficulty 0.5) x 10 seeds, load cells against feet forces estimated from the servo torques (period mean), XM430-W350 and AX-12A models; plus the XM430 with point-sampled torque and with a 2 N threshold; 20 s at 20 Hz."
duration: 20.0
seeds: 10
families:
  - rough:difficulty=0.5
  - blocks:difficulty=0.5
cases: [case1, case4]
rates: [20.0]
conditions:
  xm430_load_cells: {realism: {servo: xm430_w350, effort_filter: mean}}
  xm430_estimated: {realism: {servo: xm430_w350, effort_filter: mean, foot_force: estimated}}
  xm430_estimated_2n: {realism: {servo: xm430_w350, effort_filter: mean,
                                 foot_force: estimated}, legs: {force_threshold: 2.0}}
  xm430_estimated_sample: {realism: {servo: xm430_w350, effort_filter: sample,
                                     foot_force: estimated}}
  ax12a_load_cells: {realism: {servo: ax12a, effort_filter: mean}}
  ax12a_estimated: {realism: {servo: ax12a, effort_filter: mean, foot_force: estimated}}
