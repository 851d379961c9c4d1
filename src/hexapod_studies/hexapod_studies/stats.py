"""Statistics of a campaign: bootstrap confidence intervals and the paper's claims as paired
comparisons on the same terrain and seed; numpy only, no ROS.

A claim compares two cases with one measure on every terrain, seed and rate where both ran:
d_i = m(worse)_i - m(better)_i. It *holds* when the 95 % bootstrap interval of the mean of d
lies above 0, *does not hold* when it lies below 0, and is *undecided* otherwise (the
interval holds 0, or fewer than MIN_PAIRS pairs). A claim over several comparisons (case 1
worse than each of cases 2-5) holds when all of them hold, does not hold when any does not,
and is undecided otherwise. The effect size is the mean difference and Cohen's d_z (mean / sd
of the differences).
"""
from __future__ import annotations

from dataclasses import dataclass
import math
from typing import Dict, List, Mapping, Optional, Sequence, Tuple

import numpy as np

MIN_PAIRS = 3
HOLDS, FAILS, UNDECIDED = 'holds', 'does not hold', 'undecided'


def bootstrap_ci(x: Sequence[float], level: float = 0.95, n: int = 4000,
                 seed: int = 0) -> Tuple[float, float, float]:
    """(mean, low, high): the percentile bootstrap interval of the mean (seeded: the same
    data give the same interval). NaN entries are dropped; (nan, nan, nan) when empty."""
    a = np.asarray([v for v in x if v is not None and math.isfinite(v)], float)
    if not len(a):
        return float('nan'), float('nan'), float('nan')
    if len(a) == 1:
        return float(a[0]), float('nan'), float('nan')
    rng = np.random.default_rng(seed)
    means = a[rng.integers(0, len(a), (n, len(a)))].mean(axis=1)
    lo, hi = np.quantile(means, [(1 - level) / 2, 1 - (1 - level) / 2])
    return float(a.mean()), float(lo), float(hi)


@dataclass(frozen=True)
class Comparison:
    worse: str              # the case the claim says is worse (larger measure)
    better: str
    measure: str
    pairs: int
    mean: float             # mean of m(worse) - m(better)
    low: float
    high: float
    dz: float               # Cohen's d_z
    verdict: str


def paired(rows: Sequence[Mapping], measure: str, worse: str, better: str,
           keys: Sequence[str] = ('family', 'seed', 'rate', 'condition')) -> Comparison:
    """Compare two cases on `measure` over the rows (one per run: case, the pairing keys and
    the measure), pairing runs with equal keys (a key a row lacks: None)."""
    by: Dict[Tuple, Dict[str, float]] = {}
    for r in rows:
        v = r.get(measure)
        if v is None or not isinstance(v, (int, float)) or not math.isfinite(v):
            continue
        by.setdefault(tuple(r.get(k) for k in keys), {})[r['case']] = float(v)
    d = [p[worse] - p[better] for p in by.values() if worse in p and better in p]
    mean, lo, hi = bootstrap_ci(d)
    sd = float(np.std(d, ddof=1)) if len(d) > 1 else float('nan')
    dz = mean / sd if sd and math.isfinite(sd) and sd > 0 else float('nan')
    if len(d) < MIN_PAIRS or not math.isfinite(lo):
        verdict = UNDECIDED
    elif lo > 0:
        verdict = HOLDS
    elif hi < 0:
        verdict = FAILS
    else:
        verdict = UNDECIDED
    return Comparison(worse, better, measure, len(d), mean, lo, hi, dz, verdict)


@dataclass(frozen=True)
class Claim:
    text: str
    measure: str
    pairs: Tuple[Tuple[str, str], ...]      # (worse, better)


# The paper's claims (Sect. 4-5), as (worse, better) comparisons of one measure each
CLAIMS: Tuple[Claim, ...] = tuple(
    [Claim(f'case 1 (non-adaptive) has the worst {what}', m,
           tuple(('case1', c) for c in ('case2', 'case3', 'case4', 'case5')))
     for m, what in (('roll_rms_deg', 'roll (RMS)'), ('pitch_rms_deg', 'pitch (RMS)'),
                     ('height_rms_mm', 'height variation (RMS)'))]
    + [Claim('case 4 has the lowest height variation (RMS)', 'height_rms_mm',
             tuple((c, 'case4') for c in ('case1', 'case2', 'case3', 'case5'))),
       Claim('case 4 has the lowest height variation above its feet (terrain-relative RMS)',
             'relative_height_rms_mm',
             tuple((c, 'case4') for c in ('case1', 'case2', 'case3', 'case5')))]
    + [Claim(f'case 5 is worse than cases 2-4 in {what}', m,
             tuple(('case5', c) for c in ('case2', 'case3', 'case4')))
       for m, what in (('roll_rms_deg', 'roll (RMS)'), ('pitch_rms_deg', 'pitch (RMS)'),
                       ('height_rms_mm', 'height variation (RMS)'))]
    + [Claim('more foot slippage without the reflexes (case 1)', 'slippage_mm',
             tuple(('case1', c) for c in ('case2', 'case3', 'case4', 'case5')))])


def combine(verdicts: Sequence[str]) -> str:
    if verdicts and all(v == HOLDS for v in verdicts):
        return HOLDS
    if any(v == FAILS for v in verdicts):
        return FAILS
    return UNDECIDED


def evaluate_claims(rows: Sequence[Mapping], group: Optional[str] = None
                    ) -> List[Tuple[str, Claim, str, List[Comparison]]]:
    """(group value, claim, verdict, comparisons) for every claim, over all rows or per value
    of `group` (e.g. 'family' or 'rate'), on the comparisons whose two cases ran (a claim
    none of whose comparisons can be made is left out)."""
    groups = sorted({r[group] for r in rows}, key=str) if group else [None]
    cases = {r['case'] for r in rows}
    out = []
    for g in groups:
        sel = [r for r in rows if group is None or r[group] == g]
        for claim in CLAIMS:
            pairs = [(a, b) for a, b in claim.pairs if a in cases and b in cases]
            if not pairs:
                continue
            comps = [paired(sel, claim.measure, a, b) for a, b in pairs]
            out.append((g, claim, combine([c.verdict for c in comps]), comps))
    return out


def summary(rows: Sequence[Mapping], measures: Sequence[str],
            by: Sequence[str] = ('family', 'rate', 'condition', 'case')) -> List[Dict]:
    """Mean and bootstrap 95 % interval of each measure per group, with the group's runs,
    failed runs and falls (a key a row lacks: None)."""
    groups: Dict[Tuple, List[Mapping]] = {}
    for r in rows:
        groups.setdefault(tuple(r.get(k) for k in by), []).append(r)
    out = []
    for key in sorted(groups, key=lambda k: tuple(str(v) for v in k)):
        g = groups[key]
        ok = [r for r in g if r.get('ok')]
        row: Dict = dict(zip(by, key), runs=len(g), failed=len(g) - len(ok),
                         fell=sum(1 for r in ok if r.get('fell')))
        for m in measures:
            mean, lo, hi = bootstrap_ci([r.get(m) for r in ok])
            row.update({m: mean, f'{m}_low': lo, f'{m}_high': hi})
        out.append(row)
    return out


def wilson(k: int, n: int, z: float = 1.959964) -> Tuple[float, float]:
    """The Wilson score 95 % interval of a proportion k / n ((nan, nan) when n = 0): unlike
    the normal approximation it stays within [0, 1] and is not empty at k = 0 or k = n."""
    if n <= 0:
        return float('nan'), float('nan')
    p = k / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    return max(0.0, centre - half), min(1.0, centre + half)


@dataclass(frozen=True)
class FallPoint:
    difficulty: float
    runs: int               # finished runs (a run whose node died is not counted)
    falls: int
    low: float              # Wilson 95 % interval of falls / runs
    high: float


def fall_curves(rows: Sequence[Mapping],
                terrain_of: Mapping[str, Tuple[str, Optional[float]]]
                ) -> Dict[Tuple[str, float, str], List[FallPoint]]:
    """(terrain without difficulty, rate, case) -> its fall fraction at each difficulty the
    campaign ran, in increasing difficulty; only terrains run at two difficulties or more.
    terrain_of: family spec -> (terrain, difficulty), as scenes.split_difficulty gives."""
    counts: Dict[Tuple[str, float, str], Dict[float, List[int]]] = {}
    for r in rows:
        terrain, d = terrain_of.get(r['family'], (r['family'], None))
        if d is None or not r.get('ok'):
            continue
        c = counts.setdefault((terrain, r['rate'], r['case']), {}).setdefault(d, [0, 0])
        c[0] += 1
        c[1] += bool(r.get('fell'))
    return {key: [FallPoint(d, n, k, *wilson(k, n)) for d, (n, k) in sorted(per.items())]
            for key, per in sorted(counts.items(), key=lambda kv: tuple(map(str, kv[0])))
            if len(per) >= 2}


def fall_onset(points: Sequence[FallPoint]) -> Optional[float]:
    """The lowest difficulty at which a run fell (None: none fell)."""
    return next((p.difficulty for p in points if p.falls), None)
