"""The tuning study's logic (hexapod_studies.tune) without ROS: the spec's refusals, the score,
and a whole study (trials, a crash, a fall, resume, best.yaml, report) on a stand-in for the
runs. The runs themselves are the orchestrator's, tested closed loop (tests/test_tune_run.py).
"""
import math

from hexapod_experiment.experiment import ConfigError, load_experiment
from hexapod_studies.tune import parse_tune, score, Tuner, WORST
import pytest

SPEC = dict(name='t', base='case4', family='rough:difficulty=0.5', duration=2.0,
            training_seeds=[0, 1], held_out_seeds=[5, 6, 7], trials=6,
            parameters={'legs.omega_n': {'low': 2.0, 'high': 300.0, 'log': True},
                        'legs.zeta': {'low': 0.3, 'high': 1.5}},
            objective={'roll_rms_deg': 1.0, 'slippage_mm': 0.01})


@pytest.mark.parametrize('change,words', [
    ({'parameters': {'legs.omega': {'low': 1, 'high': 2}}}, 'parameters.legs.omega: unknown'),
    ({'parameters': {'realism.force_noise_n': {'low': 0, 'high': 1}}},
     'parameters.realism.force_noise_n: not a tunable parameter'),
    ({'parameters': {'legs.zeta': {'low': 1.0, 'high': 1.0}}}, 'legs.zeta: the range .* empty'),
    ({'parameters': {'legs.zeta': {'low': 1.0, 'high': 0.5}}},
     'legs.zeta: the range .* inverted'),
    ({'parameters': {'legs.min_swing_progress': {'low': 0.0, 'high': 0.5, 'log': True}}},
     'legs.min_swing_progress: a log range must be above 0'),
    ({'parameters': {'legs.zeta': {'low': -1.0, 'high': 0.5}}}, 'parameters.legs.zeta: zeta'),
    ({'parameters': {'legs.adaptive': {'low': 0, 'high': 1}}}, 'legs.adaptive: not a number'),
    ({'objective': {'wobble': 1.0}}, 'objective.wobble: not a measure'),
    ({'objective': {'roll_rms_deg': math.nan}}, 'objective.roll_rms_deg: a weight'),
    ({'held_out_seeds': [1, 9]}, r'held_out_seeds: \[1\] are training seeds too'),
    ({'sampler': 'grid'}, 'sampler: must be one of tpe, cmaes'),
    ({'base': 'case9'}, 'base: case9'), ({'family': 'moon'}, 'family: '),
    ({'storage': 'study.db'}, 'storage: an RDB URL'), ({'trails': 3}, 'trails: unknown key'),
])
def test_a_bad_spec_is_refused_before_any_trial_naming_the_key(change, words):
    with pytest.raises(ConfigError, match=words):
        parse_tune({**SPEC, **change})


def test_the_score_is_the_mean_weighted_sum_and_a_fall_scores_worst():
    w = {'roll_rms_deg': 1.0, 'slippage_mm': 0.01}
    rows = [dict(name='a', ok=True, fell=False, roll_rms_deg=1.0, slippage_mm=100.0),
            dict(name='b', ok=True, fell=False, roll_rms_deg=3.0, slippage_mm=0.0)]
    assert score(rows, w) == (pytest.approx(2.5), '')
    assert score(rows + [dict(name='c', ok=True, fell=True)], w) == (WORST, 'c: fell')
    value, why = score([dict(name='d', ok=False, culprit='leg_lf', message='died')], w)
    assert value == WORST and 'd: failed (leg_lf: died)' in why


class StandIn(Tuner):
    """The study with its runs replaced: roll grows away from omega_n 30 and zeta 1; a trial
    whose omega_n is above 200 crashes, one whose zeta is below 0.4 falls."""

    calls = 0

    def run(self, values, seeds, where):
        StandIn.calls += 1
        if values['legs.omega_n'] > 200.0:
            raise RuntimeError('a node died in a way the test makes up')
        fell = values['legs.zeta'] < 0.4
        return [dict(name=f'{where}/s{s}', ok=True, fell=fell, slippage_mm=10.0 + s,
                     roll_rms_deg=abs(math.log(values['legs.omega_n'] / 30.0)) +
                     abs(values['legs.zeta'] - 1.0)) for s in seeds]


def test_a_study_runs_resumes_records_failures_and_writes_its_best(tmp_path):
    from optuna.trial import TrialState
    spec = parse_tune(SPEC)
    t = StandIn(spec, tmp_path, log=lambda s: None)
    t.open()
    t.optimize(4)
    assert t.completed() == 4
    first = [tr.params for tr in t.study.trials]
    t.close()
    # stopped here; a new process opens the same storage and runs only what is missing
    again = StandIn(spec, tmp_path, log=lambda s: None)
    again.open()
    assert again.completed() == 4
    again.optimize()
    trials = again.study.trials
    assert len(trials) == 6 and [tr.params for tr in trials[:4]] == first
    assert trials[4].params != trials[0].params      # the resumed sampler draws on
    for tr in trials:
        if tr.params['legs.omega_n'] > 200.0:
            assert tr.state == TrialState.FAIL
        elif tr.params['legs.zeta'] < 0.4:
            assert tr.value == WORST and 'fell' in tr.user_attrs['worst']
    best = again.best_experiment()
    exp = load_experiment(best)
    assert exp.legs['omega_n'] == pytest.approx(again.study.best_params['legs.omega_n'])
    assert exp.record_topics is None           # a full bag when it is run for itself
    report = again.report([]).read_text()
    assert f'score {again.study.best_value:.4g}' in report and 'legs.zeta' in report
    assert str(tmp_path) not in report and 'storage `study.db`' in report   # published
    assert (tmp_path / 'history.png').stat().st_size > 5000
    # a study made by another spec is not silently continued
    again.close()
    other = parse_tune({**SPEC, 'objective': {'pitch_rms_deg': 1.0}})
    with pytest.raises(ConfigError, match='made by another spec'):
        StandIn(other, tmp_path, log=lambda s: None).open()


def test_a_trial_records_only_what_the_measures_read():
    from hexapod_studies.report import MEASURED_TOPICS
    exp = parse_tune(SPEC).experiment({'legs.zeta': 0.9}, 3, 'x')
    assert exp.record_topics == list(MEASURED_TOPICS) and exp.legs['zeta'] == 0.9
    assert exp.seed == 3 and exp.scene_spec() == 'rough:difficulty=0.5,seed=3'


def test_a_cmaes_study_runs_and_is_seeded(tmp_path):
    spec = parse_tune({**SPEC, 'sampler': 'cmaes', 'sampler_seed': 3, 'trials': 5})
    values = []
    for k in range(2):
        t = StandIn(spec, tmp_path / f's{k}', log=lambda s: None)
        t.open()
        t.optimize()
        assert type(t.study.sampler).__name__ == 'CmaEsSampler' and t.completed() == 5
        values.append([tr.params for tr in t.study.trials])
    assert values[0] == values[1]          # the same seed, the same study


@pytest.mark.parametrize('url,words', [
    ('foo', 'Could not parse'), ('nosuchdb://x', 'nosuchdb'),
    ('sqlite:////no/such/directory/study.db', 'unable to open'),
    ('postgresql://user@127.0.0.1:1/db', 'Failed to import')])
def test_a_storage_optuna_cannot_open_is_one_line_and_writes_nothing(tmp_path, url, words):
    t = StandIn(parse_tune(SPEC), tmp_path, storage=url, log=lambda s: None)
    with pytest.raises(ConfigError, match=f'^--storage {url}: Optuna cannot open it .*{words}'
                       ) as e:
        t.open()
    assert '\n' not in str(e.value) and not (tmp_path / 'spec.json').exists()


def test_a_spec_refused_by_its_study_leaves_spec_json_as_it_was(tmp_path):
    first = StandIn(parse_tune(SPEC), tmp_path, log=lambda s: None)
    first.open()
    first.close()
    before = (tmp_path / 'spec.json').read_text()
    other = parse_tune({**SPEC, 'objective': {'pitch_rms_deg': 1.0}})
    with pytest.raises(ConfigError, match='made by another spec'):
        StandIn(other, tmp_path, log=lambda s: None).open()
    assert (tmp_path / 'spec.json').read_text() == before


def test_every_seed_is_checked_at_load():
    with pytest.raises(ConfigError, match=r'^training_seeds: seed 18446744073709551616: seed'):
        parse_tune({**SPEC, 'training_seeds': [0, 2**64]})
    with pytest.raises(ConfigError, match=r'^held_out_seeds: seed 18446744073709551616: seed'):
        parse_tune({**SPEC, 'held_out_seeds': [5, 2**64]})


class Crashing(StandIn):
    def run(self, values, seeds, where):
        raise RuntimeError('every run dies')


def test_a_study_whose_every_trial_failed_says_so(tmp_path):
    t = Crashing(parse_tune({**SPEC, 'trials': 2}), tmp_path, log=lambda s: None)
    t.open()
    t.optimize()
    with pytest.raises(RuntimeError, match=r'no trial of the study t finished: 2 failed '
                       r'\(trial 0: RuntimeError: every run dies\)'):
        t.best_experiment()


def test_a_study_trains_and_validates_across_families_and_rates(tmp_path):
    """training_families: every training seed on every family; validation_families x
    validation_rates: the held-out grid (the validation campaign's plan, run on the fast path
    here: fast.py is the graph bit for bit)."""
    spec = parse_tune({**SPEC, 'training_families': ['rough:difficulty=0.25',
                                                     'rough:difficulty=0.75'],
                       'validation_families': ['rough:difficulty=0.25',
                                               'rough:difficulty=1.0'],
                       'validation_rates': [20.0, 50.0], 'held_out_seeds': [5],
                       'objective': {'roll_rms_deg': 1.0, 'progress': -5.0}})
    assert spec.trained_on == ['rough:difficulty=0.25', 'rough:difficulty=0.75']
    exp = spec.experiment({}, 5, 'x', 'rough:difficulty=1.0', 50.0)
    assert exp.scene_spec().startswith('rough:') and exp.control_rate == 50.0
    t = Tuner(spec, tmp_path, log=lambda s: None, fast=True, fast_validation=True)
    t.open()
    try:
        rows = t.run({}, [0], 'one')
        assert sorted(r['family'] for r in rows) == spec.trained_on
        t.study.enqueue_trial({'legs.omega_n': 100.0, 'legs.zeta': 0.7})
        t.optimize(1)
        done = t.validate(t.best_experiment())
    finally:
        t.close()
    cells = sorted((r['family'], r['rate'], r['case']) for r in done)
    assert cells == sorted((f, r, c) for f in spec.validation_families
                           for r in (20.0, 50.0) for c in ('case4', 'best'))


@pytest.mark.parametrize('change,words', [
    ({'training_families': ['moon']}, 'training_families: unknown scene'),
    ({'validation_families': 'rough'}, 'validation_families: must be a list'),
    ({'validation_rates': [20.0, 0.0]}, 'validation_rates: must be a list of rates'),
    ({'validation_rates': [20.0, 20.0]}, 'validation_rates: a rate is listed twice'),
])
def test_bad_training_and_validation_grids_are_refused(change, words):
    with pytest.raises(ConfigError, match=words):
        parse_tune({**SPEC, **change})
