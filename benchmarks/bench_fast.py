"""The in-process path of studies (hexapod_studies.fast) against bare MuJoCo on the same scene,
measured in one invocation (prints a table; not a test).

Bare MuJoCo is the bridge's simulation alone (sim_core.SimCore: a control period of physics
steps, then its snapshot, per tick), with nothing answering it: the least a run of that
scene can cost. The fast path is the same simulation with the graph's cores answering every
tick (fast.FastRun.run), and with the run's measures (fast.measure, what a trial or a
campaign run costs). Each is timed `--repeat` times, alternating, and the ratio is bare wall
time over fast wall time (1.0: the controllers cost nothing; the issue's goal: >= 0.8).
Then, with --parts, where a tick's time goes: one more fast run with each core's call and
each message builder timed (perf_counter around the call; the rest is the loop that calls
them), in us a tick; with --profile, cProfile of one fast run, by function (its overhead
inflates the many small calls).

    source scripts/env.sh && python benchmarks/bench_fast.py [--case case4]
        [--scene paper_blocks] [--duration 20] [--repeat 2] [--parts] [--profile]
"""
import argparse
from collections import defaultdict
import cProfile
import pstats
import time
from typing import Dict

from hexapod_experiment.experiment import load_experiment, parse_experiment
from hexapod_experiment.experiment import resolve_experiment
from hexapod_sim_bridge.sim_core import make_sim
from hexapod_studies.fast import FastRun, measure


def experiment(case: str, scene: str, duration: float):
    d = load_experiment(resolve_experiment(case)).to_dict()
    d.update(scene=scene, duration=duration)
    return parse_experiment(d)


def bare(exp) -> float:
    """Wall seconds of the experiment's simulation alone, tick by tick."""
    sim = make_sim(exp.scene_spec(), 1.0 / exp.control_rate, timestep=exp.physics_dt)
    ticks = int(round(exp.duration * exp.control_rate))
    t0 = time.perf_counter()
    sim.snapshot()
    for _ in range(ticks):
        sim.advance()
        sim.snapshot()
    return time.perf_counter() - t0


def stepped(exp) -> float:
    run = FastRun(exp)
    t0 = time.perf_counter()
    run.run()
    return time.perf_counter() - t0


def measured(exp) -> float:
    t0 = time.perf_counter()
    measure(exp, 'bench')
    return time.perf_counter() - t0


# (owner, attribute, label) of each call --parts times
PARTS = [('hexapod_sim_bridge.core:BridgeCore', 'advance', 'physics (bridge.advance)'),
         ('hexapod_sim_bridge.core:BridgeCore', 'sense', 'sensors (bridge.sense)'),
         ('hexapod_sim_bridge.core:BridgeCore', 'command', 'commands into the bridge'),
         ('hexapod_state_estimation.estimator:StateEstimator', 'tick', 'estimator'),
         ('hexapod_gait_planner.core:PlannerCore', 'tick', 'planner'),
         ('hexapod_leg_controller.core:LegCore', 'tick', 'six legs\' controllers'),
         ('hexapod_leg_controller.core:LegCore', 'target_problem', 'legs\' input checks'),
         ('hexapod_leg_controller.core:LegCore', 'force_problem', 'legs\' input checks'),
         ('hexapod_leg_controller.core:LegCore', 'joints_problem', 'legs\' input checks'),
         ('hexapod_studies.fast', 'pose_message', 'messages: /body/pose'),
         ('hexapod_studies.fast', 'odometry_message', 'messages: /odom'),
         ('hexapod_studies.fast', 'ground_truth_messages', 'messages: ground truth'),
         ('hexapod_studies.fast', 'leg_state', 'messages: leg states'),
         ('hexapod_studies.fast', '_leg_tick', 'targets to leg ticks')]


def parts(exp, every_state: bool = True) -> Dict[str, float]:
    """Seconds of one fast run spent in each of PARTS' calls, and in the rest of it."""
    import importlib
    spent: Dict[str, float] = defaultdict(float)
    saved = []
    for where, name, label in PARTS:
        module, _, cls = where.partition(':')
        owner = getattr(importlib.import_module(module), cls) if cls else \
            importlib.import_module(module)
        f = getattr(owner, name)
        saved.append((owner, name, f))

        def timed(*a, _f=f, _label=label, **k):
            t0 = time.perf_counter()
            try:
                return _f(*a, **k)
            finally:
                spent[_label] += time.perf_counter() - t0
        setattr(owner, name, timed)
    try:
        run = FastRun(exp, every_state=every_state)
        t0 = time.perf_counter()
        run.run()
        wall = time.perf_counter() - t0
    finally:
        for owner, name, f in saved:
            setattr(owner, name, f)
    spent['the rest (the loop, the timing)'] = wall - sum(spent.values())
    return dict(spent)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--case', default='case4')
    ap.add_argument('--scene', default='paper_blocks')
    ap.add_argument('--duration', type=float, default=20.0)
    ap.add_argument('--repeat', type=int, default=2)
    ap.add_argument('--parts', action='store_true')
    ap.add_argument('--profile', action='store_true')
    args = ap.parse_args()
    exp = experiment(args.case, args.scene, args.duration)
    rows = {'bare MuJoCo': [], 'fast path (cores)': [], 'fast path + measures': []}
    for _ in range(args.repeat):
        for name, fn in zip(rows, (bare, stepped, measured)):
            rows[name].append(fn(exp))
    print(f'{args.case} on {args.scene}, {args.duration:g} s sim at {exp.control_rate:g} Hz, '
          f'{args.repeat} runs each, alternating')
    print(f'| {"": <22} | wall (s) | real-time factor | bare / this |')
    print('| --- | ---: | ---: | ---: |')
    base = min(rows['bare MuJoCo'])
    for name, walls in rows.items():
        w = min(walls)
        print(f'| {name: <22} | {w:8.3f} | {args.duration / w:16.1f} | {base / w:11.2f} |')
    ticks = args.duration * exp.control_rate
    print(f'cores per tick: {(min(rows["fast path (cores)"]) - base) / ticks * 1e3:.3f} ms; '
          f'physics per tick: {base / ticks * 1e3:.3f} ms')
    if args.parts:
        print(f'\nwhere a tick of the fast path (cores) goes, us a tick ({ticks:g} ticks):')
        for name, sec in sorted(parts(exp).items(), key=lambda kv: -kv[1]):
            print(f'| {name} | {sec / ticks * 1e6:.0f} |')
    if args.profile:
        prof = cProfile.Profile()
        prof.enable()
        stepped(exp)
        prof.disable()
        pstats.Stats(prof).sort_stats('tottime').print_stats(25)


if __name__ == '__main__':
    main()
