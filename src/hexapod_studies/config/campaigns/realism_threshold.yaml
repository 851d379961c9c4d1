# The touchdown threshold against the load cells' noise: where do false touchdowns (an early
# touchdown detected while the foot is in the air) start, for each threshold? Case 4 on rough
# ground, 3 seeds, force noise 0.1-0.8 N x force_threshold 1-3 N (issue 24.7).
name: realism_threshold
description: "Case 4, rough difficulty 0.5 x 3 seeds, force noise 0.1, 0.2, 0.3, 0.4, 0.6, 0.8 N x touchdown threshold 1, 1.5, 2, 3 N; 20 s at 20 Hz."
duration: 20.0
seeds: 3
families:
  - rough:difficulty=0.5
cases: [case4]
rates: [20.0]
conditions:
  threshold_1_noise_0.1: {legs: {force_threshold: 1.0}, realism: {force_noise_n: 0.1}}
  threshold_1_noise_0.2: {legs: {force_threshold: 1.0}, realism: {force_noise_n: 0.2}}
  threshold_1_noise_0.3: {legs: {force_threshold: 1.0}, realism: {force_noise_n: 0.3}}
  threshold_1_noise_0.4: {legs: {force_threshold: 1.0}, realism: {force_noise_n: 0.4}}
  threshold_1_noise_0.6: {legs: {force_threshold: 1.0}, realism: {force_noise_n: 0.6}}
  threshold_1_noise_0.8: {legs: {force_threshold: 1.0}, realism: {force_noise_n: 0.8}}
  threshold_1.5_noise_0.1: {legs: {force_threshold: 1.5}, realism: {force_noise_n: 0.1}}
  threshold_1.5_noise_0.2: {legs: {force_threshold: 1.5}, realism: {force_noise_n: 0.2}}
  threshold_1.5_noise_0.3: {legs: {force_threshold: 1.5}, realism: {force_noise_n: 0.3}}
  threshold_1.5_noise_0.4: {legs: {force_threshold: 1.5}, realism: {force_noise_n: 0.4}}
  threshold_1.5_noise_0.6: {legs: {force_threshold: 1.5}, realism: {force_noise_n: 0.6}}
  threshold_1.5_noise_0.8: {legs: {force_threshold: 1.5}, realism: {force_noise_n: 0.8}}
  threshold_2_noise_0.1: {legs: {force_threshold: 2.0}, realism: {force_noise_n: 0.1}}
  threshold_2_noise_0.2: {legs: {force_threshold: 2.0}, realism: {force_noise_n: 0.2}}
  threshold_2_noise_0.3: {legs: {force_threshold: 2.0}, realism: {force_noise_n: 0.3}}
  threshold_2_noise_0.4: {legs: {force_threshold: 2.0}, realism: {force_noise_n: 0.4}}
  threshold_2_noise_0.6: {legs: {force_threshold: 2.0}, realism: {force_noise_n: 0.6}}
  threshold_2_noise_0.8: {legs: {force_threshold: 2.0}, realism: {force_noise_n: 0.8}}
  threshold_3_noise_0.1: {legs: {force_threshold: 3.0}, realism: {force_noise_n: 0.1}}
  threshold_3_noise_0.2: {legs: {force_threshold: 3.0}, realism: {force_noise_n: 0.2}}
  threshold_3_noise_0.3: {legs: {force_threshold: 3.0}, realism: {force_noise_n: 0.3}}
  threshold_3_noise_0.4: {legs: {force_threshold: 3.0}, realism: {force_noise_n: 0.4}}
  threshold_3_noise_0.6: {legs: {force_threshold: 3.0}, realism: {force_noise_n: 0.6}}
  threshold_3_noise_0.8: {legs: {force_threshold: 3.0}, realism: {force_noise_n: 0.8}}
