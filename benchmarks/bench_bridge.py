"""Benchmark of the sim bridge (prints figures; not a test).

From one run: the bare MuJoCo real-time factor of the same model and physics step; the
bridge's lockstep real-time factor with a trivial command echo node (posture_hold) in another
process, and the ratio; the tick-period jitter in realtime mode (median, p99, max).

    source scripts/env.sh && python benchmarks/bench_bridge.py [--sim-time 30]
"""
import argparse
from pathlib import Path
import re
import sys
import tempfile
import time

from hexapod_bringup.process_group import ProcessGroup
from hexapod_bringup.session import DomainLock
from hexapod_sim_bridge.sim_core import make_sim


def bare_mujoco_rtf(sim_time: float) -> float:
    sim = make_sim('flat', 0.05)
    n = int(round(sim_time / 0.05))
    t0 = time.perf_counter()
    for _ in range(n):
        sim.advance()
        sim.snapshot()
    return sim_time / (time.perf_counter() - t0)


def bridge_stats(mode: str, sim_time: float, log_dir: Path) -> dict:
    lock = DomainLock(use_env=False)
    with ProcessGroup(log_dir / mode, lock.env()) as group:
        group.start('posture_hold', [sys.executable, '-m', 'hexapod_sim_bridge.posture_hold'])
        bridge = group.start('bridge', [sys.executable, '-m', 'hexapod_sim_bridge.bridge_node',
                                        '--ros-args', '-p', f'mode:={mode}',
                                        '-p', f'duration:={sim_time}'])
        bridge.wait(timeout=sim_time * 5 + 60)
        log = group.log_text('bridge')
    lock.release()
    m = re.search(r'stats: (.*)', log)
    if not m:
        raise RuntimeError(f'no stats from the bridge:\n{log}')
    return dict(kv.split('=') for kv in m.group(1).split(', '))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument('--sim-time', type=float, default=30.0, help='sim seconds per run')
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        bare = bare_mujoco_rtf(args.sim_time)
        lock = bridge_stats('lockstep', args.sim_time, Path(tmp))
        rt = bridge_stats('realtime', min(args.sim_time, 20.0), Path(tmp))
    lock_rtf = float(lock['real_time_factor'])
    print(f'bare MuJoCo (flat, dt 1 ms, 20 Hz ticks) real-time factor: {bare:8.2f}')
    print(f'bridge lockstep + posture_hold process, real-time factor:  {lock_rtf:8.2f}')
    print(f'ratio bridge / bare:                                       {lock_rtf / bare:8.3f}')
    print(f'lockstep timeouts: {lock["lockstep_timeouts"]}, ticks: {lock["ticks"]}')
    print(f'realtime tick period (ms): median {rt["tick_period_median_ms"]}, '
          f'p99 {rt["tick_period_p99_ms"]}, max {rt["tick_period_max_ms"]}; '
          f'late ticks {rt["late_ticks"]}, real-time factor {rt["real_time_factor"]}')


if __name__ == '__main__':
    main()
