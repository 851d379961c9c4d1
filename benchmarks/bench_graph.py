"""The speed targets of the lockstep graph, each measured in this one invocation (prints
figures; not a test). For where the time goes, see bench_profile.py.

- the five-case sweep (Table 1, paper block scene, `--duration` s each), start-up included,
  `--jobs` runs at a time: composed (the sweep's default) and one process per node;
- real-time factor of case 4 multi-process and composed, and its ratio to bare MuJoCo stepping
  of the same model and step (advance + sensor snapshot, no ROS), at 20 Hz and at 500 Hz;
- graph start-up (launch to first tick), peak memory per process.

    source scripts/env.sh && python benchmarks/bench_graph.py [--duration 30] [--jobs 2]
"""
import argparse
import os
from pathlib import Path
import statistics
import tempfile
import time

from hexapod_bringup.pool import run_many
from hexapod_experiment.experiment import experiments_dir, TABLE1
from hexapod_experiment.experiment import load_experiment
from hexapod_bringup.orchestrator import run_experiment
from hexapod_sim_bridge.sim_core import make_sim


def bare_rtf(scene: str, rate: float, sim_time: float) -> float:
    sim = make_sim(scene, 1.0 / rate)
    t0 = time.perf_counter()
    for _ in range(int(round(sim_time * rate))):
        sim.advance()
        sim.snapshot()
    return sim_time / (time.perf_counter() - t0)


def sweep(tmp: Path, duration: float, jobs: int, composed: bool):
    runs = []
    for case in TABLE1:
        exp = load_experiment(experiments_dir() / f'{case}.yaml')
        exp.duration = duration
        runs.append((exp, tmp / case))
    t0 = time.monotonic()
    results = run_many(runs, jobs, composed=composed, progress=False)
    wall = time.monotonic() - t0
    bad = [r.message for r in results if not r.ok]
    if bad:
        raise SystemExit(f'sweep failed: {bad}')
    return wall, results


def case4(tmp: Path, name: str, rate: float, duration: float, composed: bool):
    exp = load_experiment(experiments_dir() / 'case4.yaml')
    exp.duration, exp.control_rate = duration, rate
    res = run_experiment(exp, tmp / name, composed=composed, progress=False)
    if not res.ok:
        raise SystemExit(f'{name}: {res.message}')
    return res


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument('--duration', type=float, default=30.0, help='sim s per sweep case')
    parser.add_argument('--jobs', type=int, default=os.cpu_count() or 1)
    parser.add_argument('--fast-duration', type=float, default=5.0,
                        help='sim s of the 500 Hz runs')
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        sweep_c, res_c = sweep(tmp / 'sweep_composed', args.duration, args.jobs, True)
        sweep_p, res_p = sweep(tmp / 'sweep_processes', args.duration, args.jobs, False)
        runs = {(rate, composed): case4(tmp, f'c4_{rate:g}_{composed}', rate,
                                        args.duration if rate == 20.0 else args.fast_duration,
                                        composed)
                for rate in (20.0, 500.0) for composed in (False, True)}
    bare = {rate: bare_rtf('paper_blocks', rate, args.duration if rate == 20 else
                           args.fast_duration) for rate in (20.0, 500.0)}
    print(f'five-case sweep, {args.duration:g} s sim each, {args.jobs} at a time, start-up '
          f'included: composed {sweep_c:.1f} s wall, one process per node {sweep_p:.1f} s '
          '(target <= 30 s)')
    for rate, target in ((20.0, (0.5, 0.8)), (500.0, (0.3, None))):
        print(f'{rate:g} Hz: bare MuJoCo real-time factor {bare[rate]:.2f}')
        for composed, goal in ((False, target[0]), (True, target[1])):
            r = runs[(rate, composed)]
            label = 'composed' if composed else 'multi-process'
            goal_text = f' (target >= {goal})' if goal else ''
            print(f'  {label:<14} real-time factor {r.real_time_factor:6.2f}, ratio to bare '
                  f'{r.real_time_factor / bare[rate]:.3f}{goal_text}')
    starts = [r.startup_time for r in res_p]
    starts_c = [r.startup_time for r in res_c]
    print(f'graph start-up (launch to first tick): multi-process median '
          f'{statistics.median(starts):.2f} s, max {max(starts):.2f} s; composed median '
          f'{statistics.median(starts_c):.2f} s (runs {args.jobs} at a time)')
    multi = runs[(20.0, False)]
    print('peak memory per process (case 4, MiB): ' + ', '.join(
        f'{n} {b / 2**20:.0f}' for n, b in sorted(multi.peak_memory.items())))


if __name__ == '__main__':
    main()
