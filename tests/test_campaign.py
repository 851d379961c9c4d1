"""A campaign end to end: 2 terrains x 2 seeds x 2 cases x 3 s on the graph, killed (SIGKILL)
part way and resumed: the resumed campaign runs only what had no result, leaves nothing
running, keeps every bag, and gives the table an uninterrupted campaign gives (the reference
and the resumed rest run with --fast: the graph's measures, tests/test_fast_run.py)."""
import csv
import os
from pathlib import Path
import signal
import subprocess
import sys
import time

from hexapod_studies.campaign_spec import estimate_seconds, parse_campaign
from hexapod_studies.results import read_results
from hexapod_experiment.experiment import resolve_experiment
from hexapod_experiment.experiment import ConfigError
import pytest
import yaml

CLI = [sys.executable, '-m', 'hexapod_cli.cli', '-q', 'campaign']
SPEC = dict(name='tiny', duration=3.0, seeds=2, cases=['case1', 'case4'],
            families=['rough:difficulty=0.5', 'stairs:direction=0,difficulty=1'])
MEASURED = ('name', 'ok', 'roll_rms_deg', 'height_rms_mm', 'slippage_mm', 'progress', 'fell')


def _table(root: Path):
    with open(root / 'runs.csv') as f:
        return [{k: row[k] for k in MEASURED} for row in csv.DictReader(f)]


def _graph_processes(root: Path):
    out = subprocess.run(['pgrep', '-f', str(root)], capture_output=True, text=True).stdout
    return [int(p) for p in out.split() if int(p) != os.getpid()]


@pytest.mark.ros
def test_a_killed_campaign_resumes_to_the_same_table(tmp_path):
    spec = tmp_path / 'tiny.yaml'
    spec.write_text(yaml.safe_dump(SPEC))
    env = {k: v for k, v in os.environ.items() if k != 'ROS_DOMAIN_ID'}
    whole = tmp_path / 'whole'      # the reference table: on the fast path, which measures
    out = subprocess.run([*CLI, str(spec), '--out', str(whole), '--fast'], env=env,
                         capture_output=True, text=True, timeout=600)   # what the graph does
    assert out.returncode == 0, out.stdout + out.stderr
    assert len(read_results(whole)) == 8 and (whole / 'report' / 'report.md').exists()

    cut = tmp_path / 'cut'
    proc = subprocess.Popen([*CLI, str(spec), '--out', str(cut)], env=env,
                            start_new_session=True, stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL)
    try:
        deadline = time.monotonic() + 300
        while time.monotonic() < deadline and len(read_results(cut)) < 2:
            time.sleep(0.2)
        os.killpg(proc.pid, signal.SIGKILL)     # the CLI and its workers, not the graphs
        proc.wait(timeout=30)
    finally:
        if proc.poll() is None:
            proc.kill()
    done = len(read_results(cut))
    assert 2 <= done < 8
    deadline = time.monotonic() + 30            # the graphs die with their parents
    while _graph_processes(cut) and time.monotonic() < deadline:
        time.sleep(0.5)
    assert not _graph_processes(cut)
    # the rest on the fast path (the graph's measures): what is tested here is the resume
    out = subprocess.run([*CLI, str(spec), '--out', str(cut), '--fast'], env=env,
                         capture_output=True, text=True, timeout=600)
    assert out.returncode == 0, out.stdout + out.stderr
    assert f'{done} done, {8 - done} to run' in out.stdout
    assert _table(cut) == _table(whole)
    # a run killed half way keeps its bag, renamed
    interrupted = list((cut / 'runs').glob('*.interrupted-*'))
    assert all(p.is_dir() for p in interrupted)


@pytest.mark.parametrize('change,words', [
    (dict(famlies=['flat']), 'famlies: unknown key'),
    (dict(families=['moon']), "unknown scene 'moon'"),
    (dict(families=['rough:hight=1']), "unknown parameter 'hight'"),
    (dict(cases=['case9']), 'case9'),
    (dict(rates=[0]), 'rates'),
    (dict(seeds=0), 'seeds'),
    (dict(duration=float('nan')), 'duration'),
    (dict(rates=[33.0]), 'physics step'),
])
def test_a_bad_spec_is_refused_by_name_before_anything_runs(change, words):
    with pytest.raises((ConfigError, ValueError), match=words):
        parse_campaign({**SPEC, **change}, resolve_experiment)


def test_the_plan_is_the_product_and_keys_change_with_config_and_revision():
    camp = parse_campaign(SPEC, resolve_experiment)
    plan = camp.plan('rev1')
    assert len(plan) == 2 * 2 * 2 and len({r.key for r in plan}) == 8
    assert plan[0].experiment.scene_spec() == 'rough:difficulty=0.5,seed=0'
    assert {r.key for r in camp.plan('rev1')} == {r.key for r in plan}
    assert not {r.key for r in camp.plan('rev2')} & {r.key for r in plan}
    # the same experiment under two case names: two runs
    twin = parse_campaign({**SPEC, 'cases': ['case4', str(resolve_experiment('case4'))]},
                          resolve_experiment)
    assert len({r.key for r in twin.plan('rev1')}) == 8


def test_over_an_hour_needs_yes(tmp_path):
    spec = tmp_path / 'big.yaml'
    big = {**SPEC, 'seeds': 40, 'duration': 600.0}      # 160 runs of 10 min
    # checked first: a smaller estimate would start the runs below
    plan = parse_campaign(big, resolve_experiment).plan('x')
    assert estimate_seconds(plan, os.cpu_count() or 1) > 3600
    spec.write_text(yaml.safe_dump(big))
    out = subprocess.run([*CLI, str(spec), '--out', str(tmp_path / 'big')],
                         capture_output=True, text=True, timeout=120)
    assert out.returncode == 2 and '--yes' in out.stderr
    assert not (tmp_path / 'big').exists()


def test_every_shipped_spec_is_valid():
    from hexapod_studies.campaign_spec import campaigns_dir
    specs = sorted(campaigns_dir().glob('*.yaml'))
    assert {p.stem for p in specs} >= {'table1', 'beyond_paper', 'difficulty'}
    for p in specs:
        from hexapod_studies.campaign_spec import load_campaign
        assert load_campaign(p, resolve_experiment).plan('x')


def test_the_report_gives_falls_against_difficulty(tmp_path):
    from hexapod_studies.campaign_report import write_campaign_report
    from hexapod_studies.results import result_row
    camp = parse_campaign({**SPEC, 'families': ['rough:difficulty=0.25', 'rough:difficulty=1',
                                                'flat']}, resolve_experiment)
    plan = camp.plan('x')
    results = {}
    for r in plan:                              # case 1 falls on seed 1 at difficulty 1
        fell = r.case == 'case1' and r.family == 'rough:difficulty=1' and r.seed == 1
        results[r.key] = result_row(r, True, '', '', '', dict(fell=fell, roll_rms_deg=1.0))
    report = write_campaign_report(tmp_path, camp, plan, results).read_text()
    assert '## Falls against difficulty' in report
    assert '| rough | 20 | case1 | 1 | 0/2 [0.00, 0.66] | 1/2 [0.09, 0.91] |' in report
    assert '| rough | 20 | case4 | none fell | 0/2' in report
    assert 'flat' not in report.split('## Falls against difficulty')[1].split('![')[0]
    with open(tmp_path / 'report' / 'falls.csv') as f:
        assert len(list(csv.DictReader(f))) == 4
    assert (tmp_path / 'report' / 'falls_vs_difficulty.png').stat().st_size > 10000


def test_plot_labels_are_short():
    from hexapod_studies.campaign_report import short_label
    assert short_label('slope:direction=0,difficulty=0.5') == 'slope up, d 0.5'
    assert short_label('stairs:direction=1,rise=0.02') == 'stairs down rise 0.02'
    assert short_label('rough:difficulty=1') == 'rough, d 1'
    assert short_label('paper_blocks') == 'paper_blocks'


@pytest.mark.parametrize('change,words', [
    (dict(rates=[20.0, 20.0000001]), 'alike'),
    (dict(families=['blocks:count=10', 'blocks:count=10,']), 'same terrain'),
    (dict(name='../escaped'), 'name: '),
    (dict(description=['a', 'list']), 'description: '),
])
def test_runs_that_would_collide_and_bad_names_are_refused(change, words):
    with pytest.raises(ConfigError, match=words):
        parse_campaign({**SPEC, **change}, resolve_experiment)
    twin = parse_campaign({**SPEC, 'cases': ['case4', str(resolve_experiment('case4'))]},
                          resolve_experiment)
    names = [r.name for r in twin.plan('rev1')]
    assert len(set(names)) == len(names) and all(len(n) <= 100 for n in names)


def test_a_million_run_spec_is_refused_at_once_from_its_counts(tmp_path):
    spec = tmp_path / 'huge.yaml'
    per_seed = len(SPEC['families']) * len(SPEC['cases']) * len(SPEC.get('rates', [20.0]))
    spec.write_text(yaml.safe_dump({**SPEC, 'seeds': 10**6 // per_seed}))     # 10^6 runs
    t0 = time.monotonic()
    out = subprocess.run([*CLI, str(spec), '--out', str(tmp_path / 'huge')],
                         capture_output=True, text=True, timeout=120)
    assert out.returncode == 2 and '1000000 runs' in out.stderr and '--yes' in out.stderr
    assert time.monotonic() - t0 < 60          # no run was planned (it took minutes)
    assert not (tmp_path / 'huge').exists()


CONDITIONS = {'ideal': {}, 'noise_0.3': {'realism': {'force_noise_n': 0.3}},
              'noisy_world': {'realism': {'force_noise_n': [0.1, 0.5]},
                              'legs': {'force_threshold': 2.0}}}


def test_conditions_are_an_axis_merged_into_every_case():
    camp = parse_campaign({**SPEC, 'conditions': CONDITIONS}, resolve_experiment)
    plan = camp.plan('rev1')
    assert len(plan) == 2 * 2 * 2 * 3 and len({r.key for r in plan}) == 24
    assert len({r.name for r in plan}) == 24
    by = {(r.family, r.seed, r.condition, r.case): r.experiment for r in plan}
    fam = SPEC['families'][0]
    assert by[(fam, 0, 'ideal', 'case4')].realism == {}
    assert by[(fam, 0, 'noise_0.3', 'case1')].realism == {'force_noise_n': 0.3}
    assert by[(fam, 0, 'noise_0.3', 'case1')].legs['adaptive'] is False   # the case's own
    world = [by[(fam, s, 'noisy_world', 'case4')] for s in (0, 1)]
    assert world[0].legs['force_threshold'] == 2.0
    drawn = [w.realism_values()['force_noise_n'] for w in world]
    assert drawn[0] != drawn[1] and all(0.1 <= d <= 0.5 for d in drawn)
    # the two cases of a seed run the same world (their pairs compare like with like)
    assert by[(fam, 1, 'noisy_world', 'case1')].realism_values()['force_noise_n'] == drawn[1]
    # no conditions: the runs of the campaign as before; a condition is part of a run's key
    plain = parse_campaign(SPEC, resolve_experiment).plan('rev1')
    assert all(r.condition == '' for r in plain)
    assert not {r.key for r in plain} & {r.key for r in plan if r.condition == 'ideal'}


@pytest.mark.parametrize('conditions,words', [
    ({'a b': {}}, "conditions: 'a b' is not a label"),
    ({'x': {'scene': 'flat'}}, 'conditions.x.scene: not a section'),
    ({'x': {'realism': {'force_noise_n': -1.0}}}, 'conditions.x: case1: realism.force_noise_n'),
    ({'x': {'legs': {'omega': 3.0}}}, 'conditions.x: case1: legs.omega: unknown'),
    ({'x': {'realism': {'payload_kg': 9.0}}}, 'conditions.x: case1: realism: payload_kg'),
    ({'x': []}, 'conditions.x: must be a mapping'), ([], 'conditions: must be')])
def test_a_bad_condition_is_refused_naming_it(conditions, words):
    with pytest.raises(ConfigError, match=words):
        parse_campaign({**SPEC, 'conditions': conditions}, resolve_experiment)


def test_the_report_gives_claims_and_falls_per_condition(tmp_path):
    from hexapod_studies.campaign_report import write_campaign_report
    from hexapod_studies.results import result_row
    camp = parse_campaign({**SPEC, 'seeds': 4, 'conditions': CONDITIONS}, resolve_experiment)
    plan = camp.plan('x')
    results = {}
    for r in plan:        # case 1 worse in roll everywhere; falls under noise on seed 0
        fell = r.condition == 'noise_0.3' and r.seed == 0
        roll = (2.0 if r.case == 'case1' else 1.0) + 0.1 * r.seed
        results[r.key] = result_row(r, True, '', '', '', dict(
            fell=fell, roll_rms_deg=roll, false_touchdowns=3 if r.condition != 'ideal' else 0))
    report = write_campaign_report(tmp_path, camp, plan, results).read_text()
    assert '| noise_0.3 | case 1 (non-adaptive) has the worst roll (RMS) | **holds**' in report
    assert '2 terrains x 4 seeds x 1 rates x 2 cases x 3 conditions' in report
    assert '| noise_0.3 / rough:difficulty=0.5 | case 1 (non-adaptive) has the worst roll' \
        in report
    assert '## Falls per condition' in report
    assert '| noise_0.3 | 2/8 [0.07, 0.59]; 3.0 | 2/8 [0.07, 0.59]; 3.0 |' in report
    assert '| ideal | 0/8 [0.00, 0.32]; 0.0 | 0/8 [0.00, 0.32]; 0.0 |' in report
    with open(tmp_path / 'report' / 'falls_by_condition.csv') as f:
        assert len(list(csv.DictReader(f))) == 6


def test_report_only_reports_earlier_runs_by_name_and_runs_nothing(tmp_path):
    from hexapod_studies.results import append_result, result_row
    spec = tmp_path / 'tiny.yaml'
    spec.write_text(yaml.safe_dump({**SPEC, 'conditions': CONDITIONS}))
    camp = parse_campaign({**SPEC, 'conditions': CONDITIONS}, resolve_experiment)
    out = tmp_path / 'out'
    out.mkdir()
    for r in camp.plan('an-earlier-revision')[:5]:
        append_result(out, result_row(r, True, '', '', '', dict(fell=False, roll_rms_deg=1.0)))
    done = subprocess.run([*CLI, str(spec), '--out', str(out), '--report-only'],
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stdout + done.stderr
    assert '5 of 24 runs reported' in done.stdout
    assert '5 of 24 runs finished' in (out / 'report' / 'report.md').read_text()
    assert not (out / 'runs').exists()
    empty = subprocess.run([*CLI, str(spec), '--out', str(tmp_path / 'none'), '--report-only'],
                           capture_output=True, text=True, timeout=120)
    assert empty.returncode == 2 and 'holds no run of tiny' in empty.stderr


def test_conditions_with_the_same_effect_are_runs_of_their_own(tmp_path):
    """Two conditions that change nothing (or the same thing): a key, a row each."""
    from hexapod_studies.campaign_spec import run_key
    from hexapod_studies.results import read_table, result_row, write_table
    same = {'ideal': {}, 'nothing': {}, 'noise': {'realism': {'force_noise_n': 0.3}},
            'noise_again': {'realism': {'force_noise_n': 0.3}}}
    camp = parse_campaign({**SPEC, 'conditions': same}, resolve_experiment)
    plan = camp.plan('rev1')
    assert len({r.key for r in plan}) == len(plan) == 2 * 2 * 2 * 4
    results = {r.key: result_row(r, True, '', '', '', dict(fell=False)) for r in plan}
    rows = read_table(write_table(tmp_path, plan, results))
    assert [(r['name'], r['condition']) for r in rows] == [(r.name, r.condition) for r in plan]
    # no conditions: the keys of the campaign as before (its results.jsonl still matches)
    plain = parse_campaign(SPEC, resolve_experiment).plan('rev1')
    assert [r.key for r in plain] == [run_key(r.experiment, 'rev1', r.case) for r in plain]


def test_damaged_result_lines_and_a_binary_table_are_ignored_or_refused_by_name(tmp_path):
    """results.jsonl lines of no run's shape are skipped (not a KeyError in --report-only);
    a runs.csv that is not text is refused naming the file."""
    from hexapod_studies.results import (append_result, read_results, read_table,
                                         result_row, results_by_name)
    camp = parse_campaign(SPEC, resolve_experiment)
    plan = camp.plan('rev1')
    append_result(tmp_path, result_row(plan[0], True, '', '', '', dict(fell=False)))
    with open(tmp_path / 'results.jsonl', 'a') as f:
        f.write('{"key": "abc", "ok": true}\n{"key": [1]}\n{"key": 5}\n[1, 2]\n')
    results = read_results(tmp_path)
    assert set(results) == {plan[0].key, 'abc'}
    assert list(results_by_name(plan, results)) == [plan[0].key]
    (tmp_path / 'runs.csv').write_bytes(b'\x00\xff garbage\n')
    with pytest.raises(ValueError, match='runs.csv: not a text table'):
        read_table(tmp_path / 'runs.csv')
