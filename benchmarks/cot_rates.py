"""Why the cost of transport at 20 Hz is about 3 x that at 100 Hz for the same walk: where in
a control period the servos do their positive work. Not a test: a measurement printed.

For case 4 on flat ground (and any scene given), on the fast path, at each control rate and
command interpolation asked for: the cost of transport (the joints' positive work over m g d,
metrics.cost_of_transport), the distance, and the share of the positive work done in the
first 5 ms after each new target (a staircase of held targets: the servos chase each step).
The physics steps' joint powers are read by wrapping sim_core.joint_work, which the
simulator calls once a period with them.

    source scripts/env.sh && python benchmarks/cot_rates.py [--scene flat] [--duration 20]
"""
import argparse
from pathlib import Path
from typing import Dict, List

from hexapod_experiment.experiment import load_experiment, parse_experiment
from hexapod_experiment.experiment import resolve_experiment
from hexapod_sim_bridge import sim_core
from hexapod_studies.fast import FastRun
from hexapod_studies.report import run_from_messages
import numpy as np

EARLY_S = 0.005      # the "just after a new target" window


def measure(case: str, scene: str, duration: float, rate: float, interpolation: str
            ) -> Dict[str, float]:
    d = load_experiment(resolve_experiment(case)).to_dict()
    d.update(scene=scene, duration=duration, control_rate=rate)
    d.setdefault('bridge', {})['command_interpolation'] = interpolation
    exp = parse_experiment(d)
    periods: List[np.ndarray] = []
    original = sim_core.joint_work

    def recorded(power: np.ndarray, dt: float) -> tuple:
        periods.append(np.clip(np.asarray(power) * dt, 0.0, None).sum(axis=1))
        return original(power, dt)
    sim_core.joint_work = recorded
    try:
        data, _ = FastRun(exp, every_state=False).run()
    finally:
        sim_core.joint_work = original
    m = run_from_messages(Path(exp.name), exp.to_dict(), data).metrics
    work = np.array(periods[int(0.5 * rate):])          # after the settle, as the measures
    early = max(1, int(round(EARLY_S / exp.physics_dt)))
    return dict(cot=m.cost_of_transport, distance=m.distance,
                early_share=float(work[:, :early].sum() / work.sum()),
                early_time_share=early / work.shape[1])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--case', default='case4')
    ap.add_argument('--scene', default='flat')
    ap.add_argument('--duration', type=float, default=20.0)
    args = ap.parse_args()
    print(f'{args.case} on {args.scene}, {args.duration:g} s; positive work in the first '
          f'{EARLY_S * 1e3:g} ms of each period')
    print('| rate (Hz) | targets | cost of transport | distance (m) | work in the first 5 ms '
          '| of the time |')
    print('| ---: | --- | ---: | ---: | ---: | ---: |')
    for rate, interpolation in ((20.0, 'hold'), (20.0, 'linear'), (100.0, 'hold'),
                                (100.0, 'linear')):
        r = measure(args.case, args.scene, args.duration, rate, interpolation)
        print(f'| {rate:g} | {interpolation} | {r["cot"]:.2f} | {r["distance"]:.3f} | '
              f'{100 * r["early_share"]:.0f} % | {100 * r["early_time_share"]:.0f} % |',
              flush=True)


if __name__ == '__main__':
    main()
