"""Lossless recording under load (prints a table; not a test).

Runs N short lockstep experiments at each control rate beside H CPU hogs (busy Python
processes) and checks every bag tick by tick: for every tick stamp of /clock, every per-tick
topic holds its messages (hexapod_recording.ticks.incomplete_ticks: the six joint commands, the six
targets and states, the sensors).

    source scripts/env.sh && python benchmarks/bench_lossless.py [--runs 20] [--hogs 4] \
        [--rates 20 500] [--duration 3]
"""
import argparse
import multiprocessing as mp
from pathlib import Path
import tempfile
import time

from hexapod_recording.bag import message_stamps
from hexapod_experiment.experiment import parse_experiment
from hexapod_bringup.graph import tick_topics
from hexapod_bringup.orchestrator import run_experiment
from hexapod_interface.topics import graph_types
from hexapod_recording.ticks import incomplete_ticks


def hog(stop) -> None:
    x = 0
    while not stop.is_set():
        x = (x * 31 + 7) % 1_000_003


def bag_gaps(bag: Path):
    """(tick stamps, incomplete ticks) of a bag."""
    stamps = list(message_stamps(bag))
    return ([s for t, s in stamps if t == '/clock'],
            incomplete_ticks(stamps, tick_topics(list(graph_types()))))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument('--runs', type=int, default=20)
    parser.add_argument('--hogs', type=int, default=4)
    parser.add_argument('--rates', type=float, nargs='+', default=[20.0, 500.0])
    parser.add_argument('--duration', type=float, default=3.0)
    parser.add_argument('--composed', action='store_true')
    args = parser.parse_args()
    stop = mp.Event()
    hogs = [mp.Process(target=hog, args=(stop,), daemon=True) for _ in range(args.hogs)]
    for h in hogs:
        h.start()
    try:
        with tempfile.TemporaryDirectory() as tmp:
            for rate in args.rates:
                complete = failed = 0
                t0 = time.monotonic()
                worst = ''
                for k in range(args.runs):
                    exp = parse_experiment(dict(name=f'r{rate:g}_{k}', scene='paper_blocks',
                                                duration=args.duration, control_rate=rate))
                    bag = Path(tmp) / exp.name
                    res = run_experiment(exp, bag, composed=args.composed, progress=False)
                    if not res.ok:
                        failed += 1
                        worst = res.message
                        continue
                    ticks, gaps = bag_gaps(bag)
                    expected = int(round(args.duration * rate)) + 1
                    if not gaps and len(ticks) == expected:
                        complete += 1
                    else:
                        worst = (f'{exp.name}: {len(ticks)}/{expected} ticks, '
                                 f'{len(gaps)} incomplete, first {gaps[:1]}')
                print(f'{rate:g} Hz, {args.duration:g} s, {args.hogs} hogs: {complete}/'
                      f'{args.runs} bags complete tick by tick, {failed} runs failed '
                      f'({time.monotonic() - t0:.0f} s){"; " + worst if worst else ""}',
                      flush=True)
    finally:
        stop.set()
        for h in hogs:
            h.join(timeout=5)


if __name__ == '__main__':
    main()
