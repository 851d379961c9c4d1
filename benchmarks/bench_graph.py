"""Benchmark of the whole graph (prints figures; not a test).

From one run: the wall time of the five-case sweep (Table 1, paper block scene, 30 s each);
the real-time factor of the multi-process graph and of the composed graph (one process, one
executor) against bare MuJoCo stepping of the same model; graph start-up time; peak memory
per node.

    source scripts/env.sh && python benchmarks/bench_graph.py [--duration 30]
"""
import argparse
from pathlib import Path
import tempfile
import time

from hexapod_bringup.cli import experiments_dir
from hexapod_bringup.experiment import load_experiment
from hexapod_bringup.orchestrator import run_experiment
from hexapod_sim_bridge.sim_core import make_sim


def bare_rtf(scene: str, sim_time: float) -> float:
    sim = make_sim(scene, 0.05)
    t0 = time.perf_counter()
    for _ in range(int(round(sim_time / 0.05))):
        sim.advance()
        sim.snapshot()
    return sim_time / (time.perf_counter() - t0)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument('--duration', type=float, default=30.0)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        results = {}
        t0 = time.monotonic()
        for i in range(1, 6):
            exp = load_experiment(experiments_dir() / f'case{i}.yaml')
            exp.duration = args.duration
            results[i] = run_experiment(exp, Path(tmp) / f'case{i}', progress=False)
            assert results[i].ok, results[i].message
        sweep_wall = time.monotonic() - t0
        exp = load_experiment(experiments_dir() / 'case4.yaml')
        exp.duration = args.duration
        composed = run_experiment(exp, Path(tmp) / 'case4_composed', composed=True,
                                  progress=False)
        assert composed.ok, composed.message
    bare = bare_rtf('paper_blocks', args.duration)
    multi = results[4]
    print(f'five-case sweep ({args.duration:g} s sim each): {sweep_wall:.1f} s wall '
          f'(start-up included)')
    print(f'bare MuJoCo (paper_blocks, dt 1 ms, 20 Hz snapshots) real-time factor: '
          f'{bare:.2f}')
    print(f'multi-process graph (case 4) real-time factor: {multi.real_time_factor:.2f} '
          f'(ratio to bare {multi.real_time_factor / bare:.3f})')
    print(f'composed graph (case 4) real-time factor:      {composed.real_time_factor:.2f} '
          f'(ratio to bare {composed.real_time_factor / bare:.3f})')
    starts = [r.startup_time for r in results.values()]
    print(f'graph start-up (launch to first tick), multi-process: median '
          f'{sorted(starts)[2]:.2f} s, max {max(starts):.2f} s; composed '
          f'{composed.startup_time:.2f} s')
    print('peak memory per process (case 4, MiB): ' + ', '.join(
        f'{n} {b / 2**20:.0f}' for n, b in sorted(multi.peak_memory.items())))
    print('peak memory composed (MiB): ' + ', '.join(
        f'{n} {b / 2**20:.0f}' for n, b in sorted(composed.peak_memory.items())))


if __name__ == '__main__':
    main()
