"""Where a lockstep tick's wall time goes (prints a table; not a test).

One run of case 4 per set-up (multi-process and composed; the EventsExecutor the project
uses and, with --executors events single, rclpy's SingleThreadedExecutor), each recorded with
the recorder in the tick barrier. For each: wall time per tick, real-time factor and its ratio
to bare MuJoCo measured in the same invocation, the bridge's own split (physics, publishing
the sensors, waiting for the graph), and the CPU time per tick of every process from the
first tick to the end. Below, what one tick's Python work costs when measured alone (the
leg controller, the planner, building and (de)serialising the messages), so that what is left
of each process's CPU is the executor and DDS.

With --realtime S: the same graph in real-time mode for S s at 20 Hz and 100 Hz (the bridge
paced by the wall clock): tick period median / p99 / max, late ticks, real-time factor,
commands the bridge accepted against the commands the legs sent, and states per leg.

    source scripts/env.sh && python benchmarks/bench_profile.py [--duration 10] [--rate 20]
        [--executors events single] [--realtime 20]
"""
import argparse
import os
from pathlib import Path
import tempfile
import time
from typing import Callable, Dict

from hexapod_recording.bag import decode_topics
from hexapod_experiment.experiment import experiments_dir
from hexapod_experiment.experiment import load_experiment
from hexapod_bringup.orchestrator import run_experiment
from hexapod_sim_bridge.sim_core import make_sim


def bare_ms_per_tick(scene: str, rate: float, ticks: int) -> float:
    sim = make_sim(scene, 1.0 / rate)
    t0 = time.perf_counter()
    for _ in range(ticks):
        sim.advance()
        sim.snapshot()
    return (time.perf_counter() - t0) / ticks * 1e3


def bridge_stats(bag: Path) -> Dict[str, str]:
    """The bridge's last /diagnostics values in the bag (its closing statistics)."""
    last: Dict[str, str] = {}
    for _, msg in decode_topics(bag, ['/diagnostics'])['/diagnostics']:
        for st in msg.status:
            if st.name == 'sim_bridge':
                last = {kv.key: kv.value for kv in st.values}
    return last


def us_per_call(fn: Callable[[], object], n: int = 2000) -> float:
    fn()
    t0 = time.perf_counter()
    for _ in range(n):
        fn()
    return (time.perf_counter() - t0) / n * 1e6


def python_work() -> Dict[str, float]:
    """Microseconds of the Python work of one tick's pieces, each measured alone."""
    import numpy as np
    from geometry_msgs.msg import WrenchStamped
    from hexapod_description.kinematics import LegKinematics
    from hexapod_description.robot import JOINT_NAMES, LEGS, load_robot
    from hexapod_gait_planner.gait import GaitParams, GaitPlanner
    from hexapod_leg_controller.leg import LegController, LegParams, LegTick
    from hexapod_msgs.msg import LegState, LegTarget
    from rclpy.serialization import deserialize_message, serialize_message
    from sensor_msgs.msg import JointState
    robot = load_robot()
    leg = LegController(LegKinematics(robot, 'lf'), LegParams(), 0.05)
    tick = LegTick(0.0, 1, 0.5, 3, np.array([0.15, 0.1, -0.08]), np.array([0.0, 0.015, 0.0]))
    planner = GaitPlanner(GaitParams(), {g: robot.standing_foot(g) for g in LEGS})
    js = JointState(name=list(JOINT_NAMES), position=[0.0] * 18, velocity=[0.0] * 18,
                    effort=[0.0] * 18)
    raw = {t.__name__: serialize_message(t()) for t in (WrenchStamped, LegTarget, LegState)}
    raw['JointState'] = serialize_message(js)
    out = {'leg controller step (IK, impedance, contact)':
           us_per_call(lambda: leg.step(tick, np.array([0.0, 0.0, 4.0]),
                                        np.array([0.1, 0.2, -1.0]))),
           'planner: six targets': us_per_call(lambda: [planner.target(g, 2.3) for g in LEGS])}
    types = dict(JointState=JointState, WrenchStamped=WrenchStamped, LegTarget=LegTarget,
                 LegState=LegState)
    for name, data in raw.items():
        out[f'deserialise {name}'] = us_per_call(lambda: deserialize_message(data, types[name]))
        msg = deserialize_message(data, types[name])
        out[f'serialise {name}'] = us_per_call(lambda: serialize_message(msg))
    return out


def realtime_rows(seconds: float, tmp: str) -> None:
    from hexapod_recording.bag import bag_info
    from hexapod_description.robot import LEGS
    print(f'\nreal time, case 4, {seconds:g} s, multi-process:\n')
    print('| rate | tick period median / p99 / max (ms) | late ticks | RTF | commands '
          'accepted / sent | leg states per tick (min) |')
    print('| ---: | --- | ---: | ---: | ---: | ---: |')
    for rate in (20.0, 100.0):
        exp = load_experiment(experiments_dir() / 'case4.yaml')
        exp.duration, exp.control_rate, exp.mode = seconds, rate, 'realtime'
        bag = Path(tmp) / f'realtime_{rate:g}'
        res = run_experiment(exp, bag, progress=False)
        if not res.ok:
            raise SystemExit(f'real time {rate:g} Hz: {res.message}')
        st = bridge_stats(bag)
        counts = {t: v['count'] for t, v in bag_info(bag)['topics'].items()}
        sent = counts.get('/joint_commands', 0)
        ticks = int(st['ticks']) + 1
        states = min(counts.get(f'/legs/{leg}/state', 0) for leg in LEGS)
        print(f'| {rate:g} Hz | {st["tick_period_median_ms"]} / {st["tick_period_p99_ms"]} / '
              f'{st["tick_period_max_ms"]} | {st["late_ticks"]} of {st["ticks"]} | '
              f'{st["real_time_factor"]} | {st["accepted_commands"]} / {sent} (recorded) | '
              f'{states / ticks:.3f} |')


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument('--duration', type=float, default=10.0, help='sim seconds per run')
    parser.add_argument('--rate', type=float, default=20.0, help='control rate (Hz)')
    parser.add_argument('--executors', nargs='+', default=['events'],
                        choices=['events', 'single'])
    parser.add_argument('--realtime', type=float, default=0.0, metavar='S',
                        help='also real-time runs of S s at 20 and 100 Hz')
    args = parser.parse_args()
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for executor in args.executors:
            os.environ['HEXAPOD_EXECUTOR'] = executor
            for composed in (False, True):
                exp = load_experiment(experiments_dir() / 'case4.yaml')
                exp.duration, exp.control_rate = args.duration, args.rate
                label = f'{"composed" if composed else "multi-process"}, {executor}'
                bag = Path(tmp) / label.replace(', ', '_')
                res = run_experiment(exp, bag, composed=composed, progress=False)
                if not res.ok:
                    raise SystemExit(f'{label}: {res.message}')
                rows.append((label, res, bridge_stats(bag)))
        os.environ.pop('HEXAPOD_EXECUTOR')
    ticks = int(round(args.duration * args.rate))
    bare = bare_ms_per_tick('paper_blocks', args.rate, ticks)
    period = 1e3 / args.rate
    print(f'case 4, paper_blocks, {args.rate:g} Hz control, 1 ms physics, '
          f'{args.duration:g} s sim; bare MuJoCo {bare:.3f} ms per tick '
          f'(real-time factor {period / bare:.1f})\n')
    print('| set-up | wall ms/tick | RTF | ratio to bare | bridge physics | bridge publish '
          '| bridge waiting | CPU ms/tick by process |')
    print('| --- | ---: | ---: | ---: | ---: | ---: | ---: | --- |')
    for label, res, st in rows:
        n = max(res.ticks, 1)
        wall = res.wall_time / n * 1e3
        phys = float(st.get('physics_ms_per_tick', 'nan'))
        pub = float(st.get('publish_ms_per_tick', 'nan'))
        cpu = ', '.join(f'{k} {v * 1e3 / n:.2f}' for k, v in sorted(res.cpu_time.items()))
        total = sum(res.cpu_time.values()) * 1e3 / n
        print(f'| {label} | {wall:.2f} | {res.real_time_factor:.2f} | '
              f'{res.real_time_factor / (period / bare):.3f} | {phys:.2f} | {pub:.2f} | '
              f'{wall - phys - pub:.2f} | {cpu}; total {total:.1f} |')
    print('\nPython work of one tick, each piece alone (us):')
    for k, v in python_work().items():
        print(f'  {k:<48} {v:8.1f}')
    if args.realtime:
        with tempfile.TemporaryDirectory() as tmp:
            realtime_rows(args.realtime, tmp)
    print('\nRead: "bridge waiting" is the wall time from the sensors out to the last command '
          'and the recorder\'s acknowledgement in; the CPU of a process beyond its Python work '
          'is the executor and Fast DDS (per message delivered).')


if __name__ == '__main__':
    main()
