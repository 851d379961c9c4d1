# Do the paper's claims (case 1 against case 4) survive a robot less ideal than MuJoCo's?
# Two terrain families, 6 seeds, force noise 0.1 / 0.3 / 1 N, a latency of 5 and 20 ms each
# way (sensors and commands), and the two Dynamixel servo models of robot.yaml (issue 24.7).
name: realism_claims
description: "Case 1 against case 4 on rough and random blocks (difficulty 0.5) x 6 seeds, ideal and with force noise 0.1, 0.3, 1 N, latency 5 and 20 ms each way, the XM430-W350 and AX-12A servo models; 20 s at 20 Hz."
duration: 20.0
seeds: 6
families:
  - rough:difficulty=0.5
  - blocks:difficulty=0.5
cases: [case1, case4]
rates: [20.0]
conditions:
  ideal: {}
  noise_0.1: {realism: {force_noise_n: 0.1}}
  noise_0.3: {realism: {force_noise_n: 0.3}}
  noise_1: {realism: {force_noise_n: 1.0}}
  latency_5: {realism: {sensor_latency_ms: 5.0, command_latency_ms: 5.0}}
  latency_20: {realism: {sensor_latency_ms: 20.0, command_latency_ms: 20.0}}
  xm430_w350: {realism: {servo: xm430_w350}}
  ax12a: {realism: {servo: ax12a}}
