"""Statistics of a campaign: paired comparisons on the same terrain and seed, their tests
corrected for the many comparisons of a table, intervals and the effect a design can detect;
no ROS (numpy and scipy.stats).

A claim compares two cases with one measure on every terrain, seed and rate where both ran:
d_i = m(worse)_i - m(better)_i, i = 1..n pairs. Each comparison has

- the two-sided Wilcoxon signed-rank test of d (exact for n <= 50 without ties; zeros
  dropped), p; with n pairs the smallest p it can give is 2 / 2^n (0.0625 at 5 pairs: no
  verdict from 5 pairs at all);
- Holm-Bonferroni over the comparisons of its table (every comparison the table makes):
  p_holm;
- the t 95 % interval of the mean of d (per comparison, not adjusted; its coverage at the
  campaigns' pair counts is tested by simulation: test_stats.py, benchmarks/coverage.py);
- Cohen's d_z (mean / sd of d) and the smallest mean difference the design detects with 80 %
  power at the 5 % level by a paired t test, (t_{0.975,n-1} + t_{0.8,n-1}) sd / sqrt(n).

It *holds* when p_holm < 0.05 and the mean is > 0, *does not hold* when p_holm < 0.05 and the
mean is < 0, and is *undecided* otherwise: always with fewer than MIN_PAIRS pairs, and when the
mean difference is below what a real robot's instruments resolve (NEGLIGIBLE: a simulation
repeats exactly, so a consistent difference of 1e-5 mm is significant and means nothing). A claim
over several comparisons (case 1 worse than each of cases 2-5) holds when all of them hold,
does not hold when any does not, and is undecided otherwise.
"""
from __future__ import annotations

from dataclasses import dataclass, replace
import math
from typing import Dict, List, Mapping, Optional, Sequence, Tuple

import numpy as np
from scipy import stats as st

MIN_PAIRS = 3
ALPHA, POWER = 0.05, 0.8
HOLDS, FAILS, UNDECIDED = 'holds', 'does not hold', 'undecided'
# the smallest mean difference a verdict rests on, per measure: about what a robot's
# instruments resolve (an IMU's attitude 0.01 deg, a motion capture's height 0.01 mm, a
# foot's track 0.1 mm)
NEGLIGIBLE = {'roll_rms_deg': 0.01, 'pitch_rms_deg': 0.01, 'height_rms_mm': 0.01,
              'relative_height_rms_mm': 0.01, 'slippage_mm': 0.1}


def _finite(x: Sequence[float]) -> np.ndarray:
    return np.asarray([v for v in x if v is not None and math.isfinite(v)], float)


def mean_ci(x: Sequence[float], level: float = 0.95) -> Tuple[float, float, float]:
    """(mean, low, high): the t interval of the mean (None and NaN entries dropped); the
    interval is NaN with fewer than 2 values, the mean too when there are none."""
    a = _finite(x)
    if not len(a):
        return float('nan'), float('nan'), float('nan')
    m = float(a.mean())
    if len(a) < 2:
        return m, float('nan'), float('nan')
    half = float(st.t.ppf(0.5 + level / 2, len(a) - 1) * a.std(ddof=1) / math.sqrt(len(a)))
    return m, m - half, m + half


def signed_rank_p(d: Sequence[float]) -> float:
    """Two-sided p of the Wilcoxon signed-rank test of the differences d (zeros dropped; 1.0
    when nothing is left)."""
    a = _finite(d)
    if not np.any(a != 0):
        return 1.0
    return float(st.wilcoxon(a, zero_method='wilcox', alternative='two-sided').pvalue)


def smallest_p(n: int) -> float:
    """The smallest two-sided p the signed-rank test gives with n pairs: 2 / 2^n."""
    return min(1.0, 2.0 / 2.0 ** n)


def detectable(sd: float, n: int, alpha: float = ALPHA, power: float = POWER) -> float:
    """The smallest mean difference a paired t test of n pairs with this sd of the
    differences detects with `power` at `alpha` (two-sided)."""
    if n < 2 or not math.isfinite(sd):
        return float('nan')
    df = n - 1
    return float((st.t.ppf(1 - alpha / 2, df) + st.t.ppf(power, df)) * sd / math.sqrt(n))


def holm(p: Sequence[float]) -> List[float]:
    """Holm-Bonferroni adjusted p values (NaN stays NaN and is not counted)."""
    idx = [i for i, v in enumerate(p) if math.isfinite(v)]
    m = len(idx)
    out = [float('nan')] * len(p)
    running = 0.0
    for rank, i in enumerate(sorted(idx, key=lambda i: p[i])):
        running = max(running, min(1.0, (m - rank) * p[i]))
        out[i] = running
    return out


@dataclass(frozen=True)
class Comparison:
    worse: str              # the case the claim says is worse (larger measure)
    better: str
    measure: str
    pairs: int
    mean: float             # mean of m(worse) - m(better)
    low: float              # t 95 % interval of the mean
    high: float
    dz: float               # Cohen's d_z
    p: float                # two-sided Wilcoxon signed-rank
    p_holm: float           # Holm-adjusted over the comparisons of its table
    detectable: float       # smallest mean difference detected with 80 % power
    verdict: str


def _verdict(measure: str, pairs: int, mean: float, p: float) -> str:
    if pairs < MIN_PAIRS or not math.isfinite(p) or p >= ALPHA or \
            abs(mean) < NEGLIGIBLE.get(measure, 0.0):
        return UNDECIDED
    return HOLDS if mean > 0 else FAILS if mean < 0 else UNDECIDED


def paired(rows: Sequence[Mapping], measure: str, worse: str, better: str,
           keys: Sequence[str] = ('family', 'seed', 'rate', 'condition')) -> Comparison:
    """Compare two cases on `measure` over the rows (one per run: case, the pairing keys and
    the measure), pairing runs with equal keys (a key a row lacks: None). Alone it is its own
    table (p_holm = p); adjust_table corrects a table's comparisons together."""
    by: Dict[Tuple, Dict[str, float]] = {}
    for r in rows:
        v = r.get(measure)
        if v is None or not isinstance(v, (int, float)) or not math.isfinite(v):
            continue
        by.setdefault(tuple(r.get(k) for k in keys), {})[r['case']] = float(v)
    d = [p[worse] - p[better] for p in by.values() if worse in p and better in p]
    mean, lo, hi = mean_ci(d)
    sd = float(np.std(d, ddof=1)) if len(d) > 1 else float('nan')
    dz = mean / sd if sd and math.isfinite(sd) and sd > 0 else float('nan')
    p = signed_rank_p(d) if len(d) >= MIN_PAIRS else float('nan')
    return Comparison(worse, better, measure, len(d), mean, lo, hi, dz, p, p,
                      detectable(sd, len(d)), _verdict(measure, len(d), mean, p))


def adjust_table(comps: Sequence[Comparison]) -> List[Comparison]:
    """The comparisons of one table, Holm-adjusted together and their verdicts from it."""
    adjusted = holm([c.p for c in comps])
    return [replace(c, p_holm=a, verdict=_verdict(c.measure, c.pairs, c.mean, a))
            for c, a in zip(comps, adjusted)]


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
    none of whose comparisons has a pair is left out). The result is one table: every
    comparison in it Holm-adjusted with the others."""
    groups = sorted({r[group] for r in rows}, key=str) if group else [None]
    cases = {r['case'] for r in rows}
    made = []
    for g in groups:
        sel = [r for r in rows if group is None or r[group] == g]
        for claim in CLAIMS:
            pairs = [(a, b) for a, b in claim.pairs if a in cases and b in cases]
            comps = [paired(sel, claim.measure, a, b) for a, b in pairs]
            if any(c.pairs for c in comps):     # (a measure the runs lack: left out)
                made.append((g, claim, comps))
    adjusted = iter(adjust_table([c for _, _, comps in made for c in comps]))
    out = []
    for g, claim, comps in made:
        comps = [next(adjusted) for _ in comps]
        out.append((g, claim, combine([c.verdict for c in comps]), comps))
    return out


def summary(rows: Sequence[Mapping], measures: Sequence[str],
            by: Sequence[str] = ('family', 'rate', 'condition', 'case')) -> List[Dict]:
    """Mean and t 95 % interval of each measure per group, with the group's runs, failed
    runs and falls (a key a row lacks: None)."""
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
            mean, lo, hi = mean_ci([r.get(m) for r in ok])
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
