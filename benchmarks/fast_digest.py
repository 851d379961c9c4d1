"""Every number the fast path produces, for a set of runs, written to a file and compared with
an earlier one: the check that a change meant to be for speed only left every float64 of the
cores' answers as it was (not a test: run before and after the change).

For each run (every shipped lockstep experiment, and VARIANTS: realism with a servo model and
latencies, stairs, the tip-over guard on a slope with a push, a lying start),
hexapod_studies.fast.FastRun.run with every leg's
state of every tick: every message of every measured topic, field by field, each float by its
exact bits (float.hex), and the bridge's counts. Compare prints the first difference per
topic.

    source scripts/env.sh && python benchmarks/fast_digest.py write /tmp/before.json
    ... the change ...
    source scripts/env.sh && python benchmarks/fast_digest.py compare /tmp/before.json
"""
import argparse
import array
import dataclasses
import json
import sys
from typing import Any, Dict, List

from hexapod_experiment.experiment import experiments_dir, load_experiment
from hexapod_experiment.experiment import parse_experiment, resolve_experiment, shipped_names
from hexapod_studies.fast import FastRun

# (case, scene, realism, other changes): beyond the shipped experiments, what else the cores
# decide: a servo model with noise and latencies, stairs, the tip-over guard under a push on a
# slope, a lying start that stands up
VARIANTS = [
    ('case4', 'rough:difficulty=0.6',
     dict(servo='ax12a', force_noise_n=0.5, sensor_latency_ms=15.0, command_latency_ms=10.0),
     {}),
    ('case3', 'stairs:direction=0,difficulty=0.6', {}, {}),
    ('case4_posture', 'slope:difficulty=0.9',
     dict(push_time=2.0, push_force_n=25.0, push_duration=0.3),
     dict(guard=dict(tip_over_guard=True))),
    ('case4_posture', 'flat', {}, dict(start_pose='lying', duration=9.0)),
]


def runs(duration: float) -> List[Any]:
    """(label, experiment) of every run digested: a shipped experiment with its own seed,
    labelled by its name; variant j with seed 9 + j, labelled by its case and scene. A label
    and a seed do not move when an experiment is shipped. (Before c4e35fe run k had seed k and
    label case_k, k counting the shipped lockstep experiments first: 2534fae's variants had
    seeds 9-12, as here; a digest of then compares with one of now only by hand.)"""
    lockstep = [n for n in shipped_names(experiments_dir())
                if load_experiment(resolve_experiment(n)).mode == 'lockstep']
    out = []
    for k, (case, scene, realism, change) in enumerate(
            [(n, None, {}, {}) for n in lockstep] + VARIANTS):
        d = load_experiment(resolve_experiment(case)).to_dict()
        d.update(name=case, duration=duration, realism=realism)
        if scene:
            d.update(scene=scene, seed=9 + k - len(lockstep))
        d.update(change)
        out.append((f'{case} {scene or ""}'.strip(), parse_experiment(d)))
    return out


def exact(msg: Any) -> Any:
    """A message's content as JSON values, every float by its bits."""
    if isinstance(msg, float):
        return msg.hex()
    if isinstance(msg, (bytes, bytearray)):
        return list(msg)
    if isinstance(msg, (list, tuple, array.array)) or type(msg).__name__ == 'ndarray':
        return [exact(x) for x in msg]
    if hasattr(msg, 'get_fields_and_field_types'):
        return {n: exact(getattr(msg, n)) for n in msg.get_fields_and_field_types()}
    if dataclasses.is_dataclass(msg):
        return {f.name: exact(getattr(msg, f.name)) for f in dataclasses.fields(msg)}
    if hasattr(msg, 'item'):                # a numpy scalar
        return exact(msg.item())
    return msg


def digest(duration: float) -> Dict[str, Any]:
    out = {}
    for label, exp in runs(duration):
        data, counts = FastRun(exp).run()
        out[label] = dict(counts={k: exact(v) for k, v in counts.items()},
                          topics={t: [[ns, exact(m)] for ns, m in msgs]
                                  for t, msgs in data.items()})
        print(f'{label}: {sum(len(m) for m in data.values())} messages', flush=True)
    return out


def compare(before: Dict[str, Any], after: Dict[str, Any]) -> int:
    bad = 0
    for label in before:
        if label not in after:
            print(f'{label}: missing')
            bad += 1
            continue
        b, a = before[label], after[label]
        if b['counts'] != a['counts']:
            print(f'{label}: counts {b["counts"]} != {a["counts"]}')
            bad += 1
        for topic, msgs in b['topics'].items():
            other = a['topics'].get(topic)
            if other != msgs:
                k = next((i for i, (x, y) in enumerate(zip(msgs, other or [])) if x != y),
                         min(len(msgs), len(other or [])))
                print(f'{label} {topic}: differs from message {k} of {len(msgs)}')
                bad += 1
    print('identical' if not bad else f'{bad} differences')
    return bad


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('action', choices=('write', 'compare'))
    ap.add_argument('file')
    ap.add_argument('--duration', type=float, default=10.0)
    args = ap.parse_args()
    if args.action == 'write':
        with open(args.file, 'w') as f:
            json.dump(digest(args.duration), f)
        return
    with open(args.file) as f:
        before = json.load(f)
    sys.exit(1 if compare(before, digest(args.duration)) else 0)


if __name__ == '__main__':
    main()
