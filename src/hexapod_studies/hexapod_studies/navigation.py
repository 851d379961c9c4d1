"""The `navigation` study: square routes walked by the goal follower on the odometry alone,
per terrain family x seed, on the fast path; how far from each waypoint the robot really
was when the follower said it ended there, and what the estimate believed.

Per waypoint, at the tick its goal ended (the outcome's time, /odom's clock):

    truth      the ground truth (/body/pose, world) in the odom frame aligned at the first
               tick (as odometry.py: the truth's x, y and yaw there put on the estimate's)
    err_truth  |p_truth - waypoint|    the arrival error, in the ground truth
    err_odom   |p_odom - waypoint|     what the estimate believed it was
    yaw_err    the estimate's heading less the aligned truth's (deg), what it got wrong

and whether it is within 5 % of the route's length (the sum of its legs from the odom
origin: 2.0 m for the 0.5 m square). A waypoint never walked (the run diverged, or the
duration ended first) has NaN errors and counts as missed.

    python -m hexapod_studies.navigation --out DIR [--seeds N] [--families ...]
        [--duration S] [--attitude A] [--imu-filter mean|sample] [--sensors CONDITION]

The simulated IMU reports its period's mean rates by default here (realism imu_filter: mean,
what an IMU's low-pass filter decimated to the control rate reports; sample, the physics
step's at the tick, is the bridge's default and Table 1's).

writes DIR/runs.csv (one row a waypoint) and DIR/summary.md (one row a family).
"""
from __future__ import annotations

import argparse
import csv
import math
import multiprocessing
from pathlib import Path
import time
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple

from hexapod_sim_bridge.realism import IMU_FILTERS
import numpy as np

from .odometry import _arrays

SQUARE = ((0.5, 0.0), (0.5, 0.5), (0.0, 0.5), (0.0, 0.0, 0.0))
FAMILIES = ('flat', 'blocks:difficulty=0.5', 'rough:difficulty=0.5',
            'stairs:direction=0,difficulty=0.5')
WITHIN = 0.05                  # the goal: within this share of the route's length
DURATION = 200.0               # s of simulation per run
IMU_FILTER = 'mean'            # the simulated IMU of the study (realism.py's imu_filter)
FIELDS = ('family', 'seed', 'index', 'wx', 'wy', 'reached', 'code', 't', 'truth_x', 'truth_y',
          'odom_x', 'odom_y', 'err_truth', 'err_odom', 'yaw_err', 'within', 'error')


def route_length(route: Sequence[Sequence[float]]) -> float:
    """The sum of the route's legs, the first from the odom origin (m)."""
    before, total = (0.0, 0.0), 0.0
    for w in route:
        total += math.hypot(w[0] - before[0], w[1] - before[1])
        before = (w[0], w[1])
    return total


def truth_in_odom(odom: Sequence[Tuple[int, Any]], truth: Sequence[Tuple[int, Any]]
                  ) -> Tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The ticks both have (stamp ns), the estimate's x, y there, the truth's x, y in the
    odom frame aligned at the first of them (odometry.py's alignment), and the estimate's
    yaw less the aligned truth's (rad, wrapped)."""
    to, po, yo = _arrays(odom, True)
    tt, pt, yt = _arrays(truth, False)
    common, io, it = np.intersect1d(to, tt, return_indices=True)
    po, yo, pt, yt = po[io, :2], yo[io], pt[it, :2], yt[it]
    c, s = math.cos(yt[0] - yo[0]), math.sin(yt[0] - yo[0])
    turn = np.array([[c, s], [-s, c]])                                  # world -> odom, yaw
    yaw = (yo - yo[0]) - (yt - yt[0])
    return common, po, (pt - pt[0]) @ turn.T + po[0], (yaw + math.pi) % (2 * math.pi) - math.pi


def waypoint_errors(results: Sequence[Any], odom: Sequence[Tuple[int, Any]],
                    truth: Sequence[Tuple[int, Any]], length: float) -> List[Dict[str, Any]]:
    """One row per route.WaypointResult: where the truth and the estimate were (odom frame)
    at the last tick at or before the waypoint's end, their distances to it, and whether the
    truth's is within WITHIN x `length`."""
    rows = []
    stamps, po, pt, yaw = truth_in_odom(odom, truth) if odom and truth else (None,) * 4
    for r in results:
        w, o = r.waypoint, r.outcome
        row = dict(index=r.index, wx=w.x, wy=w.y, reached=bool(o.reached), code=o.code.name,
                   t=o.t, truth_x=math.nan, truth_y=math.nan, odom_x=math.nan,
                   odom_y=math.nan, err_truth=math.nan, err_odom=math.nan,
                   yaw_err=math.nan, within=False)
        if stamps is not None and math.isfinite(o.t):
            k = max(int(np.searchsorted(stamps, round(o.t * 1e9), side='right')) - 1, 0)
            row.update(truth_x=float(pt[k, 0]), truth_y=float(pt[k, 1]),
                       odom_x=float(po[k, 0]), odom_y=float(po[k, 1]),
                       err_truth=float(math.hypot(pt[k, 0] - w.x, pt[k, 1] - w.y)),
                       err_odom=float(math.hypot(po[k, 0] - w.x, po[k, 1] - w.y)),
                       yaw_err=float(math.degrees(yaw[k])))
            row['within'] = bool(row['err_truth'] <= WITHIN * length)
        rows.append(row)
    return rows


def experiment_dict(family: str, seed: int, duration: float, attitude: str = '',
                    imu_filter: str = IMU_FILTER,
                    condition: Optional[Mapping[str, Mapping[str, Any]]] = None
                    ) -> Dict[str, Any]:
    """Case 4 on `family` (a scene spec) with the square as its route, its gait's stroke 0
    (the robot stands until the follower commands), the terrain picked by `seed`; the
    estimator's `attitude` ('' : its default), the simulated IMU's `imu_filter`, and a
    campaign condition's sections over them (sensors: odometry_condition)."""
    from hexapod_experiment.experiment import load_experiment, resolve_experiment
    d = load_experiment(resolve_experiment('case4')).to_dict()
    d.update(scene=family, duration=float(duration), seed=int(seed),
             route=[list(w) for w in SQUARE], gait=dict(d['gait'], stroke=0.0))
    if attitude:
        d['estimator'] = dict(attitude=attitude)
    d['realism'] = dict(d.get('realism') or {}, imu_filter=imu_filter)
    for section, values in (condition or {}).items():
        d[section] = {**(d.get(section) or {}), **values}
    return d


def odometry_condition(name: str) -> Dict[str, Dict[str, Any]]:
    """The sections of condition `name` of the shipped odometry campaign (its sensors: the
    odometry study's, docs/odometry.md); '' : none. ValueError naming the known ones."""
    if not name:
        return {}
    from .campaign_spec import load_campaign, resolve_campaign
    conditions = load_campaign(resolve_campaign('odometry')).conditions
    if name not in conditions:
        raise ValueError(f'--sensors {name!r}: not a condition of the odometry campaign; '
                         f'those: {", ".join(conditions)}')
    return conditions[name]


def run_one(job: Tuple[str, int, float, str, str, str]) -> List[Dict[str, Any]]:
    """One run on the fast path; its waypoints' rows (a run that failed: one row, its
    error, and the waypoints it did end)."""
    from hexapod_experiment.experiment import parse_experiment
    from hexapod_studies.fast import FastRun
    family, seed, duration, attitude, imu_filter, sensors = job
    base = dict(family=family, seed=seed, error='')
    run, data = None, {}
    try:
        d = experiment_dict(family, seed, duration, attitude, imu_filter,
                            odometry_condition(sensors))
        run = FastRun(parse_experiment(d), every_state=False)
        data, _ = run.run()
    except Exception as e:      # a divergence: the waypoints it ended, without positions
        base['error'] = f'{type(e).__name__}: {e}'.replace('\n', ' ')[:200]
    results = run.route.results if run is not None and run.route is not None else []
    rows = waypoint_errors(results, data.get('/odom', []), data.get('/body/pose', []),
                           route_length(SQUARE))
    done = {r['index'] for r in rows}
    for k, w in enumerate(SQUARE):         # not walked: missed
        if k not in done:
            rows.append(dict(index=k, wx=w[0], wy=w[1], reached=False, code='NOT_WALKED',
                             t=math.nan, err_truth=math.nan, err_odom=math.nan,
                             within=False))
    return [dict(base, **r) for r in sorted(rows, key=lambda r: r['index'])]


def summarize(rows: Sequence[Dict[str, Any]], length: float) -> List[Dict[str, Any]]:
    """Per family: runs, waypoints, reached (the follower's word), within WITHIN of the
    length in the truth, median and max of the truth's and the estimate's errors (NaN
    rows, never walked, counted as missed but left out of the errors)."""
    out = []
    for family in dict.fromkeys(r['family'] for r in rows):
        mine = [r for r in rows if r['family'] == family]
        et = np.array([r['err_truth'] for r in mine], dtype=float)
        eo = np.array([r['err_odom'] for r in mine], dtype=float)
        ey = np.abs(np.array([r.get('yaw_err', math.nan) for r in mine], dtype=float))
        et, eo, ey = et[np.isfinite(et)], eo[np.isfinite(eo)], ey[np.isfinite(ey)]

        def stat(f: Any, a: np.ndarray) -> float:
            return float(f(a)) if len(a) else math.nan
        out.append(dict(
            family=family, runs=len({r['seed'] for r in mine}), waypoints=len(mine),
            failed_runs=len({r['seed'] for r in mine if r.get('error')}),
            reached=sum(bool(r['reached']) for r in mine),
            within=sum(bool(r['within']) for r in mine),
            truth_median=stat(np.median, et), truth_max=stat(np.max, et),
            odom_median=stat(np.median, eo), odom_max=stat(np.max, eo),
            yaw_median=stat(np.median, ey), yaw_max=stat(np.max, ey)))
    return out


def summary_markdown(summary: Sequence[Dict[str, Any]], length: float) -> str:
    """The per-family table (errors in mm)."""
    lines = [f'Route length {length:.2f} m; goal: every waypoint within '
             f'{1000 * WITHIN * length:.0f} mm ({100 * WITHIN:.0f} %) in the ground truth.',
             '', '| family | runs | failed runs | waypoints | reached (follower) | within '
             f'{100 * WITHIN:.0f} % (truth) | truth median mm | truth max mm | '
             'estimate median mm | estimate max mm | heading error median / max deg | goal |',
             '| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: '
             '| --- |']
    for s in summary:
        met = 'met' if s['within'] == s['waypoints'] else 'not met'
        lines.append(
            f"| {s['family']} | {s['runs']} | {s['failed_runs']} | {s['waypoints']} | "
            f"{s['reached']} | {s['within']} ({100 * s['within'] / s['waypoints']:.0f} %) | "
            f"{1000 * s['truth_median']:.0f} | {1000 * s['truth_max']:.0f} | "
            f"{1000 * s['odom_median']:.0f} | {1000 * s['odom_max']:.0f} | "
            f"{s['yaw_median']:.0f} / {s['yaw_max']:.0f} | {met} |")
    return '\n'.join(lines) + '\n'


def write(out: Path, rows: Sequence[Dict[str, Any]]) -> str:
    """DIR/runs.csv and DIR/summary.md; the summary's text."""
    out.mkdir(parents=True, exist_ok=True)
    with open(out / 'runs.csv', 'w', newline='') as f:
        w = csv.DictWriter(f, FIELDS, extrasaction='ignore')
        w.writeheader()
        for r in rows:
            w.writerow({k: (round(v, 4) if isinstance(v, float) else v)
                        for k, v in r.items()})
    length = route_length(SQUARE)
    text = summary_markdown(summarize(rows, length), length)
    (out / 'summary.md').write_text(text)
    return text


def read_rows(path: Path) -> List[Dict[str, Any]]:
    """runs.csv back (an earlier batch's, merged by --also)."""
    rows = []
    with open(path, newline='') as f:
        for r in csv.DictReader(f):
            row: Dict[str, Any] = dict(r, seed=int(r['seed']), index=int(r['index']),
                                       reached=r['reached'] == 'True',
                                       within=r['within'] == 'True')
            for k in ('wx', 'wy', 't', 'truth_x', 'truth_y', 'odom_x', 'odom_y', 'err_truth',
                      'err_odom', 'yaw_err'):
                row[k] = float(r[k]) if r.get(k) not in (None, '') else math.nan
            rows.append(row)
    return rows


def main(argv: Optional[Sequence[str]] = None) -> int:
    p = argparse.ArgumentParser(prog='python -m hexapod_studies.navigation',
                                description=__doc__.split('\n\n')[0])
    p.add_argument('--out', type=Path, required=True)
    p.add_argument('--seeds', type=int, default=10)
    p.add_argument('--families', nargs='+', default=list(FAMILIES))
    p.add_argument('--duration', type=float, default=DURATION)
    p.add_argument('--first-seed', type=int, default=0)
    p.add_argument('--workers', type=int, default=2)
    p.add_argument('--attitude', default='', help="the estimator's attitude (docs/odometry.md"
                   "): tilt (its default), filter or imu (the IMU's own orientation)")
    p.add_argument('--imu-filter', default=IMU_FILTER, choices=IMU_FILTERS,
                   help="the simulated IMU's gyro and accelerometer per tick (realism "
                   'imu_filter, docs/realism.md): the mean of the period (default) or the '
                   'physics step at the tick')
    p.add_argument('--sensors', default='', help='a condition of the odometry campaign whose '
                   "sensors the run has (e.g. mems_imu_mean_prior: a MEMS IMU's noise and "
                   'bias, 0.3 N of force noise, the estimator told of the bias); default ideal')
    p.add_argument('--also', type=Path, nargs='*', default=[],
                   help="earlier batches' runs.csv, merged into this one's")
    a = p.parse_args(argv)
    try:
        odometry_condition(a.sensors)
    except ValueError as e:
        p.error(str(e))
    jobs = [(f, s, a.duration, a.attitude, a.imu_filter, a.sensors) for f in a.families
            for s in range(a.first_seed, a.first_seed + a.seeds)]
    t0, rows = time.time(), []
    with multiprocessing.Pool(a.workers) as pool:
        for k, got in enumerate(pool.imap(run_one, jobs)):
            rows += got
            print(f'[{k + 1}/{len(jobs)}] {got[0]["family"]} seed {got[0]["seed"]}: '
                  f'{sum(r["within"] for r in got)}/{len(got)} within '
                  f'({time.time() - t0:.0f} s)', flush=True)
    merged = [r for path in a.also for r in read_rows(path)] + rows
    print(write(a.out, sorted(merged, key=lambda r: (FAMILIES.index(r['family'])
                                                     if r['family'] in FAMILIES else 99,
                                                     r['seed'], r['index']))), end='')
    return 0


if __name__ == '__main__':
    raise SystemExit(main())
