# A short straight walk on flat ground (case 4 controllers), e.g. to try the set-up.
name: flat_demo
scene: flat
duration: 10.0
gait: {gait: tripod, start_time: 0.5}
legs: {adaptive: true, omega_n: 300.0, zeta: 0.7}
