"""What the control rate does to the impedance of Table 1 (prints a table; not a test).

The virtual mass-spring-damper of eq. (6), discretised exactly (ZOH, as the leg controller
runs it), answering a foot load that steps from 0 to 4.4 N (a third of the robot's weight) at
20, 100 and 500 Hz, for the four adaptive cases of Table 1. For each: omega_n T, the static
give K^-1 F (the same at every rate), the share of it reached after the first tick, the peak
overshoot as the controller sees it (sampled), and the ticks and milliseconds until within 2 %.
At 20 Hz every case settles within a tick or two: the cases differ only by their stiffness
(0.11 vs 0.17 mm); at 500 Hz the dynamics spans many ticks and zeta shows.

    source scripts/env.sh && python benchmarks/impedance_rates.py
"""
from hexapod_leg_controller.impedance import ImpedanceFilter
from hexapod_leg_controller.leg import LegParams
import numpy as np

CASES = {'case2': (300.0, 0.85), 'case3': (240.0, 0.85), 'case4': (300.0, 0.7),
         'case5': (240.0, 0.7)}
LOAD = 4.4     # N: a third of 1.347 kg x 9.81


def response(omega_n: float, zeta: float, rate: float, ticks: int = 400):
    f = ImpedanceFilter(LegParams().virtual_mass, omega_n, zeta, 1.0 / rate)
    # the leg drives eq. (6) with F_z = -N (N: the measured load), see leg.py
    return np.array([f.step(-LOAD) for _ in range(ticks)]), f.stiffness


def main() -> None:
    print('| case | rate (Hz) | omega_n T | static give (mm) | after 1 tick | sampled overshoot '
          '| settled (2 %) |')
    print('| --- | ---: | ---: | ---: | ---: | ---: | ---: |')
    for case, (wn, zeta) in CASES.items():
        for rate in (20.0, 100.0, 500.0):
            z, k = response(wn, zeta, rate)
            final = LOAD / k
            outside = np.nonzero(np.abs(z - final) > 0.02 * final)[0]
            settled = int(outside[-1]) + 2 if len(outside) else 1
            print(f'| {case} (wn={wn:g}, zeta={zeta:g}) | {rate:g} | {wn / rate:.2f} | '
                  f'{final * 1e3:.3f} | {z[0] / final:.2f} | {max(z.max() / final - 1, 0):.3f} '
                  f'| {settled} ticks, {settled / rate * 1e3:.0f} ms |')


if __name__ == '__main__':
    main()
