"""A campaign's report: report/ with summary.csv, claims.csv and report.md (the paper's
claims tested on paired runs, stats.py), the falls against difficulty, each case against
its variants, and the plots; no ROS."""
from __future__ import annotations

import csv
import math
from pathlib import Path
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple

import numpy as np

from .campaign_spec import Campaign, PlannedRun

# the measures the campaign summarises (RunMetrics fields)
MEASURES = ('roll_rms_deg', 'pitch_rms_deg', 'height_rms_mm', 'relative_height_rms_mm',
            'slippage_mm', 'progress',
            'min_stability_margin_mm', 'early_touchdowns', 'false_touchdowns',
            'touchdown_force_n',
            'detection_latency_ms', 'detection_latency_p95_ms', 'feature_share',
            'cost_of_transport',
            'mean_abs_power_w', 'odom_drift_pct', 'odom_yaw_deg_per_m', 'odom_height_rms_mm')
LABELS = {'roll_rms_deg': 'roll RMS (deg)', 'pitch_rms_deg': 'pitch RMS (deg)',
          'height_rms_mm': 'height RMS (mm)',
          'relative_height_rms_mm': 'height above feet RMS (mm)', 'slippage_mm': 'slippage (mm)',
          'progress': 'progress (m)', 'min_stability_margin_mm': 'min margin (mm)',
          'early_touchdowns': 'early touchdowns', 'false_touchdowns': 'false touchdowns',
          'touchdown_force_n': 'load at detection (N)',
          'detection_latency_ms': 'crossing to detection (ms)',
          'detection_latency_p95_ms': 'crossing to detection, p95 (ms)',
          'feature_share': 'feet on the feature (share)',
          'cost_of_transport': 'cost of transport', 'mean_abs_power_w': 'mean |joint power| (W)',
          'mean_roll_deg': 'mean roll (deg)', 'mean_pitch_deg': 'mean pitch (deg)',
          'odom_drift_pct': 'odometry drift (% of path)',
          'odom_yaw_deg_per_m': 'odometry yaw drift (deg/m)',
          'odom_height_rms_mm': 'odometry height error RMS (mm)'}


def _p(p: float) -> str:
    """A p value as a reader takes it in."""
    if p is None or not math.isfinite(p):
        return '-'
    return f'{p:.2g}' if p >= 0.001 else '<0.001'


def _fmt(v: Any, digits: int = 2) -> str:
    return '-' if v is None or (isinstance(v, float) and not math.isfinite(v)) else \
        f'{v:.{digits}f}'


# how a paired cell reads: its estimate, interval, pairs and the test behind the star
PAIRED_CELL = ('paired: mean [t 95 % interval] (pairs), or for a median-tested measure '
               '(slippage) HL: the Hodges-Lehmann median [signed-rank 95 % interval] (pairs); '
               '* p_holm < 0.05 by its test (paired t; signed-rank) over the table')


def _estimate(c: Any) -> str:
    """A comparison's estimate and interval, HL-marked when it is the Hodges-Lehmann median."""
    from .stats import MEDIAN
    return (f'{"HL " if c.test == MEDIAN else ""}{_fmt(c.estimate)} [{_fmt(c.low)}, '
            f'{_fmt(c.high)}]')


def write_campaign_report(directory: Path, camp: Campaign, plan: Sequence[PlannedRun],
                          results: Mapping[str, dict]) -> Path:
    """report/: summary.csv (every family x rate x case: runs, failures, falls, each measure's
    mean and t 95 % interval), claims.csv and report.md (the paper's claims over all runs and
    per family and rate, stats.py), and the plots. Returns report.md."""
    from .stats import summary
    out = Path(directory) / 'report'
    out.mkdir(parents=True, exist_ok=True)
    rows = [results[r.key] for r in plan if r.key in results]
    summ = summary(rows, MEASURES)
    _csv(out / 'summary.csv', summ)
    if camp.conditions:         # the claims per terrain under each condition
        rows = [dict(r, condition_family=f'{r.get("condition")} / {r["family"]}')
                for r in rows]
    claims = _claims(out, camp, rows)
    plots = _plots(out, camp, rows)
    lines = _method(camp, rows, len(plan)) + _claim_lines(claims) + _summary_lines(camp, summ)
    lines += _fall_section(out, camp, rows, plots)
    if camp.conditions:
        lines += _condition_falls(out, camp, rows)
    for base, variant in variants(camp.cases):
        lines += ['', f'## {variant} against {base} (same terrain, seed and rate; '
                  f'{PAIRED_CELL}; falls [Wilson 95 % interval])', '']
        lines += compare_cases(rows, base, variant)
    lines += [''] + [f'![{p.stem}]({p.name})' for p in plots]
    report = out / 'report.md'
    report.write_text('\n'.join(lines) + '\n')
    return report


# (title, value: None over all runs, the claim, its verdict, its comparisons)
ClaimResult = Tuple[str, Any, Any, str, List[Any]]


def _claims(out: Path, camp: Campaign, rows: Sequence[Mapping[str, Any]]
            ) -> List[ClaimResult]:
    """The paper's claims over all runs, per rate and per terrain (and per condition, and
    per condition and terrain), each comparison a row of claims.csv."""
    from .stats import evaluate_claims
    groups = [('all', None)] + [(g, g) for g in ('rate', 'family')]
    if camp.conditions:
        groups += [('condition', 'condition'), ('condition / terrain', 'condition_family')]
    claim_rows, claims = [], []
    for title, group in groups:
        for value, claim, verdict, comps in evaluate_claims(rows, group):
            for c in comps:
                claim_rows.append(dict(group=title, value='' if value is None else value,
                                       claim=claim.text, verdict=verdict, worse=c.worse,
                                       better=c.better, measure=c.measure, pairs=c.pairs,
                                       test=c.test, estimate=c.estimate, low=c.low,
                                       high=c.high, mean=c.mean, dz=c.dz,
                                       p=c.p, p_holm=c.p_holm, detectable=c.detectable,
                                       comparison=c.verdict))
            claims.append((title, value, claim, verdict, comps))
    _csv(out / 'claims.csv', claim_rows)
    return claims


def _method(camp: Campaign, rows: Sequence[Mapping[str, Any]], planned: int) -> List[str]:
    """The report's title, what ran and how a claim is decided."""
    from .stats import ALPHA, MEDIAN_TESTED, MIN_PAIRS, smallest_p
    failed = sum(1 for r in rows if not r.get('ok'))
    fell = sum(1 for r in rows if r.get('ok') and r.get('fell'))
    return [f'# Campaign {camp.name}', '', camp.description, '',
            f'{len(rows)} of {planned} runs finished ({failed} failed, {fell} fell): '
            f'{len(camp.families)} terrains x {len(camp.seeds)} seeds x '
            f'{len(camp.rates)} rates x {len(camp.cases)} cases'
            f'{f" x {len(camp.conditions)} conditions" if camp.conditions else ""}, '
            f'{camp.duration:g} s each. A claim is tested on pairs of runs on the same '
            f'terrain, seed{", condition" if camp.conditions else ""} and rate, each '
            'comparison by a two-sided test of the quantity its verdict is about: the mean '
            'difference by the paired t test, or for ' + ', '.join(sorted(MEDIAN_TESTED)) +
            ' the median (Hodges-Lehmann) by the Wilcoxon signed-rank test; its p '
            'Holm-adjusted over the distinct comparisons of its grouping (all runs; per rate; '
            'per terrain'
            f'{"; per condition; per condition and terrain" if camp.conditions else ""}): a '
            f'comparison holds when p_holm < {ALPHA:g} and that estimate is > 0, does '
            f'not hold when p_holm < {ALPHA:g} and it is < 0, and is undecided otherwise; a '
            'claim *holds* when every comparison it makes holds, *does not hold* when one does '
            f'not, and is *undecided* otherwise (always with fewer than {MIN_PAIRS} pairs; with '
            f'n pairs the signed-rank test cannot give p below 2 / 2^n: {smallest_p(5):.4f} '
            f'at 5, so a row of {len(camp.seeds)} seeds per terrain can decide no median-'
            f'tested claim when that is {ALPHA:g} or more). Each comparison: the estimate '
            '[its 95 % interval, not adjusted: t, or HL with the signed-rank interval], n pairs, '
            'p_holm, and the smallest mean difference a paired t test of the design detects '
            'with 80 % power (det.).', '']


def _claim_lines(claims: Sequence[ClaimResult]) -> List[str]:
    """The claims' table: a row per claim and grouping, its comparisons in one cell."""
    lines = ['| over | claim | verdict | comparisons (worse - better) |',
             '| --- | --- | --- | --- |']
    for title, value, claim, verdict, comps in claims:
        over = 'all runs' if value is None else f'{title} {value:g}' if isinstance(
            value, float) else f'{value}'
        detail = '; '.join(f'{c.worse[-1]}-{c.better[-1]}: {_estimate(c)}, n {c.pairs}, '
                           f'p_holm {_p(c.p_holm)}, det. {_fmt(c.detectable)}' for c in comps)
        lines.append(f'| {over} | {claim.text} | **{verdict}** | {detail} |')
    return lines


def _summary_lines(camp: Campaign, summ: Sequence[Mapping[str, Any]]) -> List[str]:
    """Every terrain x rate (x condition) x case: its runs, failures, falls and each
    measure's mean and interval."""
    cond = camp.conditions
    lines = ['', f'## Per terrain, rate{", condition" if cond else ""} and case (mean [95 % '
             'interval])', '',
             f'| terrain | rate |{" condition |" if cond else ""} case | runs | failed | '
             'fell | ' + ' | '.join(LABELS[m] for m in MEASURES) + ' |',
             f'| --- | ---: |{" --- |" if cond else ""} --- | ---: | ---: | ---: |' +
             ' ---: |' * len(MEASURES)]
    for s in summ:
        cells = [f'{_fmt(s[m])} [{_fmt(s[m + "_low"])}, {_fmt(s[m + "_high"])}]'
                 for m in MEASURES]
        where = f' {s["condition"]} |' if cond else ''
        lines.append(f'| {s["family"]} | {s["rate"]:g} |{where} {s["case"]} | {s["runs"]} | '
                     f'{s["failed"]} | {s["fell"]} | ' + ' | '.join(cells) + ' |')
    return lines


def _condition_falls(out: Path, camp: Campaign, rows: Sequence[Mapping[str, Any]]
                     ) -> List[str]:
    """Falls / finished runs of each case under each condition, with the Wilson 95 %
    interval, and the false touchdowns per run (falls_by_condition.csv)."""
    from .stats import wilson
    table, lines = [], ['', '## Falls per condition (falls / finished runs [Wilson 95 % '
                        'interval]; false touchdowns per run, mean)', '',
                        '| condition | ' + ' | '.join(camp.cases) + ' |',
                        '| --- |' + ' --- |' * len(camp.cases)]
    for cond in camp.conditions:
        cells = []
        for case in camp.cases:
            runs = [r for r in rows if r.get('ok') and r.get('condition') == cond and
                    r['case'] == case]
            k = sum(1 for r in runs if r.get('fell'))
            lo, hi = wilson(k, len(runs))
            false = [r['false_touchdowns'] for r in runs
                     if r.get('false_touchdowns') is not None]
            mean_false = float(np.mean(false)) if false else float('nan')
            table.append(dict(condition=cond, case=case, runs=len(runs), falls=k, low=lo,
                              high=hi, false_touchdowns=mean_false))
            cells.append(f'{k}/{len(runs)} [{_fmt(lo)}, {_fmt(hi)}]; {_fmt(mean_false, 1)}')
        lines.append(f'| {cond} | ' + ' | '.join(cells) + ' |')
    _csv(out / 'falls_by_condition.csv', table)
    return lines


# the measures a variant of a case is compared on (compare_cases)
COMPARED = ('roll_rms_deg', 'pitch_rms_deg', 'mean_roll_deg', 'mean_pitch_deg',
            'relative_height_rms_mm', 'height_rms_mm', 'slippage_mm', 'progress',
            'cost_of_transport')


def variants(cases: Sequence[str]) -> List[Tuple[str, str]]:
    """(base, variant) for every case named after another one of the list plus a suffix
    (case4_posture, case4_height -> case4)."""
    return [(b, v) for v in cases for b in cases if v != b and v.startswith(b + '_')]


def compare_cases(rows: Sequence[Mapping[str, Any]], base: str, variant: str,
                  measures: Sequence[str] = COMPARED) -> List[str]:
    """Markdown: `variant` against `base`, per terrain (and rate, when there are several)
    and over all runs (a row only when there are several of those): falls / finished runs of
    each with the Wilson 95 % interval, and each measure's paired difference variant - base
    over the runs on the same terrain, seed and rate, its estimate (mean, or HL for a
    median-tested measure) with its 95 % interval and the number of pairs; * where its test,
    Holm-adjusted over the table's distinct comparisons, gives p < 0.05 (stats.py)."""
    from .stats import adjust_table, ALPHA, paired, wilson
    ok = [r for r in rows if r.get('ok') and r.get('case') in (base, variant)]
    # (a measure no run has, e.g. one added after the campaign ran: left out)
    measures = [m for m in measures if any(r.get(m) is not None for r in ok)]
    rates = sorted({r['rate'] for r in ok})
    groups = sorted({(r['family'], r['rate'] if len(rates) > 1 else None) for r in ok},
                    key=lambda g: (str(g[0]), g[1] or 0))
    groups += [('all runs', None)] if len(groups) > 1 else []    # (else: the same row again)
    head = ['terrain', f'{base} falls', f'{variant} falls'] + [
        f'{LABELS[m]} {variant} - {base}' for m in measures]
    lines = ['| ' + ' | '.join(head) + ' |', '| --- |' + ' --- |' * (len(head) - 1)]
    table, falls = [], []
    for family, rate in groups:
        sel = [r for r in ok if family == 'all runs' or (
            r['family'] == family and (rate is None or r['rate'] == rate))]
        cells = [family + ('' if rate is None else f' {rate:g} Hz')]
        for case in (base, variant):
            runs = [r for r in sel if r['case'] == case]
            k = sum(1 for r in runs if r.get('fell'))
            lo, hi = wilson(k, len(runs))
            cells.append(f'{k}/{len(runs)} [{_fmt(lo)}, {_fmt(hi)}]')
        falls.append(cells)
        table.append([paired(sel, m, variant, base) for m in measures])
    adjusted = iter(adjust_table([c for row in table for c in row]))
    for cells, row in zip(falls, table):
        for _ in row:
            c = next(adjusted)
            mark = '*' if math.isfinite(c.p_holm) and c.p_holm < ALPHA else ''
            cells.append(f'{_estimate(c)} ({c.pairs}){mark}')
        lines.append('| ' + ' | '.join(cells) + ' |')
    return lines


def _fall_section(out: Path, camp: Campaign, rows: Sequence[Mapping[str, Any]],
                  plots: List[Path]) -> List[str]:
    """Where a terrain ran at several difficulties: falls / runs per difficulty with the
    Wilson 95 % interval, the difficulty of the first fall per case (falls.csv, a plot)."""
    from hexapod_description.scenes import split_difficulty
    from .stats import fall_curves, fall_onset
    curves = fall_curves(rows, {f: split_difficulty(f) for f in camp.families})
    if not curves:
        return []
    table = [dict(terrain=t, rate=rate, case=case, difficulty=p.difficulty, runs=p.runs,
                  falls=p.falls, low=p.low, high=p.high)
             for (t, rate, case), pts in curves.items() for p in pts]
    _csv(out / 'falls.csv', table)
    diffs = sorted({p.difficulty for pts in curves.values() for p in pts})
    lines = ['', '## Falls against difficulty (falls / runs [Wilson 95 % interval])', '',
             '| terrain | rate | case | first fall at | ' +
             ' | '.join(f'difficulty {d:g}' for d in diffs) + ' |',
             '| --- | ---: | --- | ---: |' + ' ---: |' * len(diffs)]
    for (t, rate, case), pts in curves.items():
        at = {p.difficulty: p for p in pts}
        onset = fall_onset(pts)
        cells = [f'{at[d].falls}/{at[d].runs} [{at[d].low:.2f}, {at[d].high:.2f}]'
                 if d in at else '-' for d in diffs]
        lines.append(f'| {t} | {rate:g} | {case} | '
                     f'{"none fell" if onset is None else f"{onset:g}"} | ' +
                     ' | '.join(cells) + ' |')
    plot = _fall_plot(out, curves)
    if plot is not None:
        plots.append(plot)
    return lines


def _fall_plot(out: Path, curves: Mapping) -> Optional[Path]:
    """Falls against difficulty, a panel per terrain where some run fell (the others are
    named below the panels: an all-zero panel says less than the table); None when no run
    fell anywhere."""
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    every = sorted({k[0] for k in curves})
    terrains = [t for t in every if any(p.falls for k, pts in curves.items() if k[0] == t
                                        for p in pts)]
    if not terrains:
        return None
    fig, axes = plt.subplots(1, len(terrains), figsize=(max(4.2 * len(terrains), 6.0), 3.6),
                             squeeze=False)
    for ax, terrain in zip(axes[0], terrains):
        for j, ((t, rate, case), pts) in enumerate(
                (k, v) for k, v in curves.items() if k[0] == terrain):
            d = np.array([p.difficulty for p in pts])
            f = np.array([p.falls / p.runs for p in pts])
            err = np.array([[fi - p.low, p.high - fi] for fi, p in zip(f, pts)]).T
            ax.errorbar(d + (j - 1) * 0.008, f, yerr=err, fmt='o-', capsize=3,
                        label=f'{case}, {rate:g} Hz')
        ax.set_title(short_label(terrain), fontsize=9)
        ax.set_xlabel('difficulty')
        ax.set_ylim(-0.05, 1.05)
        ax.grid(True, alpha=0.3)
    axes[0][0].set_ylabel('fraction of runs that fell')
    axes[0][-1].legend(fontsize=8)
    fig.suptitle('Falls against difficulty (Wilson 95 % intervals)', fontsize=10)
    calm = [short_label(t) for t in every if t not in terrains]
    if calm:
        fig.text(0.5, 0.01, 'no run fell on: ' + ', '.join(calm), ha='center', fontsize=8)
    fig.tight_layout(rect=(0, 0.05 if calm else 0, 1, 1))
    return _save_png(fig, out / 'falls_vs_difficulty')


def _csv(path: Path, rows: Sequence[Mapping[str, Any]]) -> None:
    columns: List[str] = []
    for r in rows:
        columns += [c for c in r if c not in columns]
    with open(path, 'w', newline='') as f:
        w = csv.DictWriter(f, fieldnames=columns)
        w.writeheader()
        w.writerows(rows)


def short_label(family: str) -> str:
    """A terrain spec as a plot label: 'slope:direction=0,difficulty=0.5' -> 'slope
    direction 0, d 0.5'."""
    from hexapod_description.scenes import split_difficulty
    base, d = split_difficulty(family)
    name, _, params = base.partition(':')
    words = []
    for p in filter(None, params.split(',')):
        key, _, value = p.partition('=')
        way = DIRECTIONS.get(name, {}).get(value) if key == 'direction' else None
        words.append(way or f'{key} {value}')
    label = ' '.join([name] + words)
    return label + ('' if d is None else f', d {d:g}')


# what a family's direction means, for a reader (scenes.py)
DIRECTIONS = {'slope': {'0': 'up', '1': 'down', '2': 'across'},
              'stairs': {'0': 'up', '1': 'down'}}


def _plots(out: Path, camp: Campaign, rows: Sequence[Mapping[str, Any]]) -> List[Path]:
    """Per measure: one panel per terrain, the cases' means with 95 % intervals (a series per
    rate); and the paired differences case 1 - case 4 per terrain (a dot per seed)."""
    import matplotlib
    matplotlib.use('Agg')
    ok = [r for r in rows if r.get('ok')]
    paths = [_cases_plot(out, camp, ok, measure)
             for measure in ('roll_rms_deg', 'height_rms_mm', 'slippage_mm', 'cost_of_transport')
             if any(r.get(measure) is not None for r in ok)]   # (runs from before a measure)
    if {'case1', 'case4'} <= set(camp.cases):
        paths.append(_paired_plot(out, camp, ok))
    return paths


def _cases_plot(out: Path, camp: Campaign, ok: Sequence[Mapping[str, Any]], measure: str
                ) -> Path:
    """One panel per terrain: each case's (and condition's) mean of `measure` with its 95 %
    interval, a series per rate."""
    import matplotlib.pyplot as plt
    from .stats import mean_ci
    n = len(camp.families)
    columns = [(case, cond) for cond in camp.conditions or [''] for case in camp.cases]
    cols = min(n, 4)                    # a grid of at most four panels a row
    nrows = -(-n // cols)
    fig, grid = plt.subplots(nrows, cols, figsize=(3.2 * cols, 3.0 * nrows + 0.4),
                             squeeze=False)
    axes = grid.ravel()
    for ax in axes[n:]:
        ax.set_visible(False)
    for ax, family in zip(axes, camp.families):
        for j, rate in enumerate(camp.rates):
            means, errs = [], []
            for case, cond in columns:
                m, lo, hi = mean_ci([r[measure] for r in ok if r['family'] ==
                                     family and r['rate'] == rate and
                                     r['case'] == case and
                                     r.get('condition', '') == cond and
                                     r.get(measure) is not None])
                means.append(m)
                errs.append([m - lo if math.isfinite(lo) else 0.0,
                             hi - m if math.isfinite(hi) else 0.0])
            x = np.arange(len(columns)) + (j - (len(camp.rates) - 1) / 2) * 0.15
            ax.errorbar(x, means, yerr=np.array(errs).T, fmt='o', capsize=3,
                        label=f'{rate:g} Hz')
        ax.set_xticks(range(len(columns)), [f'{c} {k}'.strip() for c, k in columns],
                      rotation=45 if len(columns) < 8 else 90, fontsize=8 if len(
                          columns) < 8 else 6)
        ax.set_title(short_label(family), fontsize=8)
        ax.grid(True, alpha=0.3)
    for row in grid:
        row[0].set_ylabel(LABELS[measure])
    axes[0].legend(fontsize=7)
    fig.suptitle(f'{LABELS[measure]}: mean and 95 % interval per terrain and case',
                 fontsize=9)
    fig.tight_layout()
    return _save_png(fig, out / f'cases_{measure}')


def _paired_plot(out: Path, camp: Campaign, ok: Sequence[Mapping[str, Any]]) -> Path:
    """The paired differences case 1 - case 4 on each terrain: a dot per seed, and their
    mean with its 95 % interval, a series per rate."""
    import matplotlib.pyplot as plt
    n = len(camp.families)
    fig, axes = plt.subplots(1, 3, figsize=(max(11.0, 1.0 * n), 3.4 + 0.12 * n))
    for ax, measure in zip(axes, ('roll_rms_deg', 'height_rms_mm', 'slippage_mm')):
        for j, rate in enumerate(camp.rates):
            for i, family in enumerate(camp.families):
                x = i + (j - (len(camp.rates) - 1) / 2) * 0.25
                _paired_dots(ax, x, f'C{j}', f'{rate:g} Hz' if i == 0 else None,
                             _differences(ok, family, rate, measure))
        ax.axhline(0, color='k', lw=0.8)
        ax.set_xticks(range(n), [short_label(f) for f in camp.families], rotation=60,
                      fontsize=7, ha='right')
        ax.set_title(f'{LABELS[measure]}\ncase 1 - case 4 (> 0: case 1 worse)', fontsize=9)
        ax.grid(True, alpha=0.3)
    axes[0].legend(fontsize=7)
    fig.suptitle('Paired differences on the same terrain and seed', fontsize=10)
    fig.tight_layout()
    return _save_png(fig, out / 'paired_case1_minus_case4')


def _differences(ok: Sequence[Mapping[str, Any]], family: str, rate: float, measure: str
                 ) -> List[float]:
    """case 1 - case 4 of `measure` on each seed (and condition) of a terrain and rate."""
    pair: Dict[Tuple[int, Any], Dict[str, float]] = {}
    for r in ok:
        if r['family'] == family and r['rate'] == rate and r.get(measure) is not None:
            pair.setdefault((r['seed'], r.get('condition')), {})[r['case']] = r[measure]
    return [p['case1'] - p['case4'] for p in pair.values() if 'case1' in p and 'case4' in p]


def _paired_dots(ax: Any, x: float, colour: str, label: Optional[str], d: Sequence[float]
                 ) -> None:
    """The differences `d` at x, a dot each, and their mean with its 95 % interval."""
    from .stats import mean_ci
    if not d:
        return
    # the seeds' dots spread a little about their mean's x, not beside it
    spread = np.linspace(-0.06, 0.06, len(d)) if len(d) > 1 else [0.0]
    ax.plot(x + np.asarray(spread), d, 'o', ms=3, alpha=0.45, color=colour,
            label=f'{label}, a seed' if label else None)
    m, lo, hi = mean_ci(d)
    if math.isfinite(lo):
        ax.errorbar([x], [m], yerr=[[m - lo], [hi - m]], fmt='_', ms=14, mew=2, color=colour,
                    capsize=4, elinewidth=1.5,
                    label=f'{label}, mean and 95 %' if label else None)


def _save_png(fig, stem: Path) -> Path:
    import matplotlib.pyplot as plt
    path = stem.with_suffix('.png')
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
