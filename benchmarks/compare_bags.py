"""Two sweeps' bags compared topic by topic, message payload by payload (the serialized CDR
bytes, in log order): the check that Table 1's runs stayed byte-identical after a change
that was meant not to change them. /diagnostics differs by design (wall-clock timings and
counts of a run) and is reported apart, not counted.

    source scripts/env.sh && python benchmarks/compare_bags.py BEFORE_SWEEP_DIR AFTER_SWEEP_DIR

Each directory is a sweep's (its case subdirectories, each with one .mcap); exit status 1
when a compared topic differs or a run or topic is missing on one side.
"""
import argparse
from collections import defaultdict
import hashlib
from pathlib import Path
import sys
from typing import Dict, List, Tuple

from mcap.reader import make_reader

IGNORED = ('/diagnostics',)


def payloads(bag: Path) -> Dict[str, List[bytes]]:
    """topic -> the payloads of its messages, in log-time order."""
    out: Dict[str, List[Tuple[int, int, bytes]]] = defaultdict(list)
    for path in sorted(bag.glob('*.mcap')):
        with open(path, 'rb') as f:
            for _, channel, message in make_reader(f).iter_messages(log_time_order=True):
                out[channel.topic].append((message.log_time, message.sequence, message.data))
    return {t: [d for _, _, d in sorted(m)] for t, m in out.items()}


def compare_run(before: Path, after: Path) -> Tuple[int, List[str]]:
    """(differing topics, report lines) of one run's two bags."""
    a, b = payloads(before), payloads(after)
    bad, lines = 0, []
    for topic in sorted(set(a) | set(b)):
        x, y = a.get(topic, []), b.get(topic, [])
        same = x == y
        digest = hashlib.sha256(b''.join(x)).hexdigest()[:12]
        what = 'identical' if same else (
            f'DIFFERS ({len(x)} vs {len(y)} messages, first at '
            f'{next((i for i, (p, q) in enumerate(zip(x, y)) if p != q), min(len(x), len(y)))})')
        ignored = topic in IGNORED
        bad += not same and not ignored
        lines.append(f'  {topic}: {len(x)} messages, {what}'
                     f'{" (not compared: wall-clock values)" if ignored else ""}'
                     f'{" sha256 " + digest if same else ""}')
    return bad, lines


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('before', type=Path)
    ap.add_argument('after', type=Path)
    args = ap.parse_args()
    runs = sorted({p.name for d in (args.before, args.after) for p in d.iterdir()
                   if p.is_dir() and any(p.glob('*.mcap'))})
    bad = 0
    for run in runs:
        x, y = args.before / run, args.after / run
        if not (x.is_dir() and y.is_dir()):
            print(f'{run}: only in {"before" if x.is_dir() else "after"}')
            bad += 1
            continue
        n, lines = compare_run(x, y)
        bad += n
        print(f'{run}: {"identical" if not n else f"{n} topics differ"}')
        print('\n'.join(lines))
    print('every compared topic byte-identical' if not bad else f'{bad} differences')
    sys.exit(1 if bad else 0)


if __name__ == '__main__':
    main()
