"""Campaign statistics on known distributions (hexapod_studies.stats)."""
import math

from hexapod_studies.stats import bootstrap_ci, CLAIMS, evaluate_claims, FAILS, HOLDS
from hexapod_studies.stats import paired, summary, UNDECIDED
import numpy as np
import pytest


def test_bootstrap_interval_covers_the_true_mean_about_95_percent_of_the_time():
    rng = np.random.default_rng(1)
    hits = 0
    for k in range(200):
        lo, hi = bootstrap_ci(rng.normal(2.0, 1.0, 30), n=1000, seed=k)[1:]
        hits += lo <= 2.0 <= hi
    assert 0.88 <= hits / 200 <= 0.99


def test_bootstrap_is_reproducible_and_shrinks_with_more_data():
    x = np.random.default_rng(2).normal(0, 1, 100)
    assert bootstrap_ci(x) == bootstrap_ci(list(x))
    wide = np.subtract(*bootstrap_ci(x[:10])[2:0:-1])
    narrow = np.subtract(*bootstrap_ci(x)[2:0:-1])
    assert narrow < wide
    assert all(math.isnan(v) for v in bootstrap_ci([]))
    assert bootstrap_ci([float('nan'), 1.0])[0] == 1.0


def _rows(effect, n=10, noise=0.1, seed=0):
    """Runs of case1 and case4 on n seeds: case1 = case4 + effect, with noise."""
    rng = np.random.default_rng(seed)
    rows = []
    for s in range(n):
        base = rng.uniform(1, 2)       # the terrain's own difficulty, shared by the pair
        for case, extra in (('case1', effect), ('case4', 0.0)):
            rows.append(dict(family='rough', seed=s, rate=20.0, case=case, ok=True,
                             roll_rms_deg=base + extra + rng.normal(0, noise)))
    return rows


def test_paired_comparison_verdicts():
    assert paired(_rows(0.5), 'roll_rms_deg', 'case1', 'case4').verdict == HOLDS
    assert paired(_rows(-0.5), 'roll_rms_deg', 'case1', 'case4').verdict == FAILS
    assert paired(_rows(0.0, noise=0.3), 'roll_rms_deg', 'case1', 'case4').verdict == \
        UNDECIDED
    assert paired(_rows(0.5, n=2), 'roll_rms_deg', 'case1', 'case4').verdict == UNDECIDED
    c = paired(_rows(0.5), 'roll_rms_deg', 'case1', 'case4')
    assert c.pairs == 10 and c.low < 0.5 < c.high and c.dz > 2


def test_pairing_removes_the_terrains_own_spread():
    # the terrain varies far more than the effect: unpaired means would not separate
    rows = _rows(0.2, n=12, noise=0.02)
    assert paired(rows, 'roll_rms_deg', 'case1', 'case4').verdict == HOLDS


def test_claims_need_all_their_cases_and_combine_their_comparisons():
    rows = []
    for s in range(8):
        for k, case in enumerate(('case1', 'case2', 'case3', 'case4', 'case5')):
            rows.append(dict(family='f', seed=s, rate=20.0, case=case, ok=True, fell=False,
                             roll_rms_deg=5.0 - k * 0.5 + 0.01 * s, pitch_rms_deg=1.0,
                             height_rms_mm=3.0 + (k == 0) - 0.5 * (k == 3),
                             slippage_mm=10.0 + 5 * (k == 0)))
    verdicts = {claim.text: v for _, claim, v, _ in evaluate_claims(rows)}
    assert len(verdicts) == len(CLAIMS)
    assert verdicts['case 1 (non-adaptive) has the worst roll (RMS)'] == HOLDS
    assert verdicts['case 1 (non-adaptive) has the worst pitch (RMS)'] == UNDECIDED
    assert verdicts['case 4 has the lowest height variation (RMS)'] == HOLDS
    assert verdicts['case 5 is worse than cases 2-4 in roll (RMS)'] == FAILS
    assert verdicts['more foot slippage without the reflexes (case 1)'] == HOLDS
    only_two = [r for r in rows if r['case'] in ('case1', 'case4')]
    partial = {claim.text: comps for _, claim, _, comps in evaluate_claims(only_two)}
    assert 'case 5 is worse than cases 2-4 in roll (RMS)' not in partial
    assert [(c.worse, c.better) for c in partial['more foot slippage without the reflexes '
                                                 '(case 1)']] == [('case1', 'case4')]


def test_summary_counts_failures_and_falls():
    rows = [dict(family='f', rate=20.0, case='case1', ok=True, fell=True, x=1.0),
            dict(family='f', rate=20.0, case='case1', ok=True, fell=False, x=3.0),
            dict(family='f', rate=20.0, case='case1', ok=False, fell=False, x=None)]
    [s] = summary(rows, ['x'])
    assert (s['runs'], s['failed'], s['fell']) == (3, 1, 1)
    assert s['x'] == pytest.approx(2.0)


def test_wilson_interval_covers_the_true_proportion_and_stays_in_0_1():
    from hexapod_studies.stats import wilson
    rng = np.random.default_rng(2)
    p, n = 0.2, 10
    hits = sum(lo <= p <= hi for lo, hi in (wilson(int(k), n) for k in rng.binomial(n, p, 2000)))
    assert 0.92 <= hits / 2000 <= 0.99
    lo, hi = wilson(0, 5)
    assert lo == 0.0 and 0.4 < hi < 0.5     # 0 of 5 still allows up to ~43 %
    lo, hi = wilson(5, 5)
    assert 0.5 < lo < 0.6 and hi == 1.0
    assert all(math.isnan(v) for v in wilson(0, 0))


def test_fall_curves_count_falls_per_difficulty_and_give_the_onset():
    from hexapod_studies.stats import fall_curves, fall_onset
    terrain_of = {'rough:difficulty=0.25': ('rough', 0.25), 'rough:difficulty=1': ('rough', 1.0),
                  'slope': ('slope', None)}
    rows = []
    for s in range(4):
        rows.append(dict(family='rough:difficulty=0.25', seed=s, rate=20.0, case='case1',
                         ok=True, fell=False))
        rows.append(dict(family='rough:difficulty=1', seed=s, rate=20.0, case='case1',
                         ok=s != 3, fell=s < 2 or s == 3))   # the dead run is not counted
        rows.append(dict(family='slope', seed=s, rate=20.0, case='case1', ok=True, fell=True))
    curves = fall_curves(rows, terrain_of)
    assert list(curves) == [('rough', 20.0, 'case1')]        # slope has no difficulty
    pts = curves['rough', 20.0, 'case1']
    assert [(p.difficulty, p.falls, p.runs) for p in pts] == [(0.25, 0, 4), (1.0, 2, 3)]
    assert fall_onset(pts) == 1.0 and fall_onset(pts[:1]) is None
