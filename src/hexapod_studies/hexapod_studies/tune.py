"""Tuning the controller per terrain: an Optuna study of the parameters a spec
names, each trial the case's experiment with the trial's values on a terrain family's training
seeds, the best validated on held-out seeds against the untuned case; no ROS here (the runs go
through the orchestrator, as a campaign's do).

    name: tune_rough
    description: what it asks
    base: case4                      # the experiment tuned (a shipped name or a YAML file)
    family: rough:difficulty=0.5     # the terrain family (a scene spec)
    duration: 20.0                   # sim s per run
    rate: 20.0                       # control rate (Hz)
    training_seeds: [0, 1, 2]        # a trial's score: the mean over these
    held_out_seeds: [10, 11, 12, 13, 14, 15, 16, 17, 18, 19]   # the validation's pairs
    trials: 40
    sampler: tpe                     # tpe (seeded) or cmaes
    sampler_seed: 0
    parameters:                      # section.key: range, within the key's own bounds
      legs.omega_n: {low: 2.0, high: 300.0, log: true}
      legs.zeta: {low: 0.3, high: 1.5}
    objective:                       # minimised: the weighted sum of these measures
      roll_rms_deg: 1.0
      pitch_rms_deg: 1.0
      slippage_mm: 0.01
      cost_of_transport: 0.1
      progress: -1.0                 # (a negative weight rewards a measure: m walked)
    training_families: [rough:difficulty=0.25, rough:difficulty=0.75]   # optional: train
                                     # across these (each seed on each), default [family]
    validation_families: [rough:difficulty=0.25, rough:difficulty=0.5, rough:difficulty=1.0]
    validation_rates: [20.0, 100.0]  # optional: validated on every family x rate (default
                                     # [family] x [rate]), each held-out seed a pair

A trial's score is the mean over the training seeds of sum_m w_m x measure_m; a run that
fell, failed its outcome check or whose node died scores WORST, and the trial records why
(its user attributes). A trial whose code raised is recorded as failed with its reason and the
study goes on. The study lives in Optuna's storage: a SQLite file in the output directory by
default (or an RDB URL), so a killed study resumes where it stopped and two workers share it;
a trial a kill interrupted (Ctrl-C, or SIGKILL: its Optuna heartbeat stops) is not counted
but run again with its parameters, and the --fast workers die with their study.
A trial's runs record only what the measures read (MEASURED_TOPICS): the same measures as the
full bag (lockstep is deterministic), a third of its size; with --fast they are stepped in one
process without DDS (fast.py: the graph's measures exactly, no bag), the validation on the
graph unless asked (`--fast-validation`: fast.py is the graph bit for bit, tests/test_fast_run.py).
"""
from __future__ import annotations

from dataclasses import dataclass, field
import json
import math
from pathlib import Path
from typing import Any, Callable, Dict, List, Mapping, Optional, Sequence, Tuple

from hexapod_experiment.experiment import ConfigError, Experiment, load_config, load_experiment
from hexapod_experiment.experiment import check_name, parse_experiment, resolve_experiment
from hexapod_experiment.experiment import SECTIONS, shipped_file, share_directory

SPEC_KEYS = {'name', 'description', 'base', 'family', 'duration', 'rate', 'training_seeds',
             'held_out_seeds', 'trials', 'sampler', 'sampler_seed', 'parameters',
             'objective', 'storage', 'training_families', 'validation_families',
             'validation_rates'}
SAMPLERS = ('tpe', 'cmaes')
# the sections a study may tune (the controller's, not the simulated robot's)
TUNABLE = ('gait', 'legs', 'posture')
WORST = 1e6       # the score of a trial whose run fell, failed or died
VALIDATION = 'validation'


def tunes_dir() -> Path:
    return share_directory('hexapod_studies', 'config/tunes', __file__)


def resolve_tune(name: str) -> Path:
    """A tune spec YAML, or a shipped one's name."""
    return shipped_file(name, tunes_dir())


@dataclass(frozen=True)
class Range:
    """One tuned parameter: section.key over [low, high] (log-uniform when log)."""

    section: str
    key: str
    low: float
    high: float
    log: bool = False
    integer: bool = False

    @property
    def name(self) -> str:
        return f'{self.section}.{self.key}'


@dataclass
class TuneSpec:
    name: str
    base: str
    family: str
    duration: float
    rate: float
    training_seeds: List[int]
    held_out_seeds: List[int]
    trials: int
    parameters: List[Range]
    objective: Dict[str, float]
    sampler: str = 'tpe'
    sampler_seed: int = 0
    storage: Optional[str] = None
    description: str = ''
    base_experiment: Optional[Experiment] = field(default=None, repr=False)
    training_families: List[str] = field(default_factory=list)    # [] : [family]
    validation_families: List[str] = field(default_factory=list)  # [] : [family]
    validation_rates: List[float] = field(default_factory=list)   # [] : [rate]

    @property
    def trained_on(self) -> List[str]:
        return self.training_families or [self.family]

    @property
    def validated_on(self) -> Tuple[List[str], List[float]]:
        return self.validation_families or [self.family], self.validation_rates or [self.rate]

    def experiment(self, values: Mapping[str, Any], seed: int, name: str,
                   family: Optional[str] = None, rate: Optional[float] = None) -> Experiment:
        """The base case with `values` (section.key -> value) on the family (or `family`), at
        the seed and the rate (or `rate`)."""
        from .report import MEASURED_TOPICS
        d = self.base_experiment.to_dict()
        d.pop('realism_world', None)
        for k, v in values.items():
            section, _, key = k.partition('.')
            d[section] = {**d.get(section, {}), key: v}
        d.update(name=name, scene=family or self.family, seed=seed,
                 control_rate=rate or self.rate, duration=self.duration,
                 record=dict(topics=list(MEASURED_TOPICS)))
        return parse_experiment(d, self.base_experiment.source)


def _number(spec: Mapping[str, Any], key: str, default: Any, kind: type = float,
            positive: bool = True) -> Any:
    v = spec.get(key, default)
    ok = not isinstance(v, bool) and isinstance(v, (int, float) if kind is float else int)
    if not ok or (kind is float and not math.isfinite(v)) or (positive and v <= 0):
        raise ConfigError(f'{key}: must be {"a finite number" if kind is float else "an integer"}'
                          f'{" > 0" if positive else ""}, got {v!r}')
    return float(v) if kind is float else v


def _seeds(spec: Mapping[str, Any], key: str) -> List[int]:
    v = spec.get(key)
    if not (isinstance(v, list) and v and all(isinstance(s, int) and not isinstance(s, bool)
                                              and s >= 0 for s in v)):
        raise ConfigError(f'{key}: must be a non-empty list of integers >= 0, got {v!r}')
    if len(set(v)) != len(v):
        raise ConfigError(f'{key}: a seed is listed twice')
    return list(v)


def _range(name: str, r: Any) -> Range:
    from hexapod_description.parameters import check_values
    section, _, key = name.partition('.')
    if section not in TUNABLE or not key:
        raise ConfigError(f'parameters.{name}: not a tunable parameter (section.key of '
                          f'{", ".join(TUNABLE)})')
    known = {p.name: p for p in SECTIONS[section]}
    if key not in known:
        raise ConfigError(f'parameters.{name}: unknown parameter; {section} has '
                          f'{", ".join(sorted(known))}')
    param = known[key]
    if isinstance(param.default, bool) or not isinstance(param.default, (int, float)):
        raise ConfigError(f'parameters.{name}: not a number (a study tunes numbers)')
    if not isinstance(r, Mapping) or set(r) - {'low', 'high', 'log'} or \
            not {'low', 'high'} <= set(r):
        raise ConfigError(f'parameters.{name}: must be {{low: L, high: H[, log: true]}}')
    try:
        low, high = (check_values(SECTIONS[section], {key: r[k]})[key] for k in ('low', 'high'))
    except ValueError as e:
        raise ConfigError(f'parameters.{name}: {e}') from None
    log = r.get('log', False)
    if not isinstance(log, bool):
        raise ConfigError(f'parameters.{name}.log: must be true or false')
    if not low < high:
        raise ConfigError(f'parameters.{name}: the range [{low:g}, {high:g}] is '
                          f'{"empty" if low == high else "inverted"} (low < high)')
    if log and low <= 0:
        raise ConfigError(f'parameters.{name}: a log range must be above 0, got low {low:g}')
    return Range(section, key, float(low), float(high), log, isinstance(param.default, int))


def parse_tune(spec: Any, resolve_case: Callable[[str], Path] = resolve_experiment
               ) -> TuneSpec:
    """A tune spec, every refusal before any trial, naming the key (ConfigError)."""
    from hexapod_description.scenes import parse_scene_spec
    if not isinstance(spec, Mapping):
        raise ConfigError('the tune spec must be a YAML mapping')
    for k in spec:
        if k not in SPEC_KEYS:
            raise ConfigError(f'{k}: unknown key; known keys: {", ".join(sorted(SPEC_KEYS))}')
    name = spec.get('name')
    if not isinstance(name, str) or not name:
        raise ConfigError('name: must be a non-empty string')
    check_name(name)
    description = spec.get('description', '')
    if not isinstance(description, str):
        raise ConfigError('description: must be a string')
    base = spec.get('base', 'case4')
    if not isinstance(base, str) or not base:
        raise ConfigError('base: must be a case name or an experiment YAML')
    try:
        base_exp = load_experiment(resolve_case(base))
    except (ConfigError, FileNotFoundError, ValueError) as e:
        raise ConfigError(f'base: {base}: {e}') from None
    family = spec.get('family')
    if not isinstance(family, str) or not family:
        raise ConfigError('family: must be a scene spec')
    try:
        parse_scene_spec(family)
    except ValueError as e:
        raise ConfigError(f'family: {e}') from None
    training, held_out = _seeds(spec, 'training_seeds'), _seeds(spec, 'held_out_seeds')
    both = sorted(set(training) & set(held_out))
    if both:
        raise ConfigError(f'held_out_seeds: {both} are training seeds too: a held-out result '
                          'must come from seeds the study never saw')
    sampler = spec.get('sampler', 'tpe')
    if sampler not in SAMPLERS:
        raise ConfigError(f'sampler: must be one of {", ".join(SAMPLERS)}, got {sampler!r}')
    params = spec.get('parameters')
    if not isinstance(params, Mapping) or not params:
        raise ConfigError('parameters: must be a non-empty mapping of section.key: range')
    ranges = [_range(k, v) for k, v in params.items()]
    weights = _objective(spec.get('objective'))
    storage = spec.get('storage')
    if storage is not None and (not isinstance(storage, str) or '://' not in storage):
        raise ConfigError(f'storage: an RDB URL (sqlite:///path, postgresql://...), got '
                          f'{storage!r}')
    tune = TuneSpec(name, base, family, _number(spec, 'duration', 20.0),
                    _number(spec, 'rate', 20.0), training, held_out,
                    _number(spec, 'trials', 30, int), ranges, weights, sampler,
                    _number(spec, 'sampler_seed', 0, int, positive=False), storage,
                    description, base_exp, _families(spec, 'training_families'),
                    _families(spec, 'validation_families'), _rates(spec))
    _check_runs(tune)
    return tune


def _families(spec: Mapping[str, Any], key: str) -> List[str]:
    """An optional list of scene specs, each parsed (ConfigError naming the key)."""
    from hexapod_description.scenes import parse_scene_spec
    v = spec.get(key, [])
    if not (isinstance(v, list) and all(isinstance(f, str) and f for f in v)):
        raise ConfigError(f'{key}: must be a list of scene specs, got {v!r}')
    if len(set(v)) != len(v):
        raise ConfigError(f'{key}: a family is listed twice')
    for f in v:
        try:
            parse_scene_spec(f)
        except ValueError as e:
            raise ConfigError(f'{key}: {e}') from None
    return list(v)


def _rates(spec: Mapping[str, Any]) -> List[float]:
    v = spec.get('validation_rates', [])
    if not (isinstance(v, list) and all(not isinstance(r, bool) and isinstance(r, (int, float))
                                        and math.isfinite(r) and r > 0 for r in v)):
        raise ConfigError(f'validation_rates: must be a list of rates (Hz) > 0, got {v!r}')
    if len(set(v)) != len(v):
        raise ConfigError('validation_rates: a rate is listed twice')
    return [float(r) for r in v]


def _objective(objective: Any) -> Dict[str, float]:
    """objective: measure -> weight, each a measure of the runs and a number other than 0."""
    from .campaign_report import MEASURES
    if not isinstance(objective, Mapping) or not objective:
        raise ConfigError('objective: must be a non-empty mapping of measure: weight')
    known = set(MEASURES) | {'mean_roll_deg', 'mean_pitch_deg'}
    weights = {}
    for m, w in objective.items():
        if m not in known:
            raise ConfigError(f'objective.{m}: not a measure; measures: '
                              f'{", ".join(sorted(known))}')
        if isinstance(w, bool) or not isinstance(w, (int, float)) or not math.isfinite(w) \
                or w == 0:
            raise ConfigError(f'objective.{m}: a weight is a finite number other than 0, '
                              f'got {w!r}')
        weights[m] = float(w)
    return weights


def _check_runs(tune: TuneSpec) -> None:
    """Every value of every range makes a valid run: its ends, together (the constraints
    between parameters, e.g. the legs' with the period); and so does every seed (e.g. a ROS
    int64), training or held out."""
    ranges, training = tune.parameters, tune.training_seeds
    for end in ('low', 'high'):
        try:
            tune.experiment({r.name: getattr(r, end) for r in ranges}, training[0], 'check')
        except ConfigError as e:
            raise ConfigError(f'parameters: at their {end} ends: {e}') from None
    for key, seeds in (('training_seeds', training[1:]), ('held_out_seeds', tune.held_out_seeds)):
        for seed in seeds:
            try:
                tune.experiment({r.name: r.low for r in ranges}, seed, 'check')
            except ConfigError as e:
                raise ConfigError(f'{key}: seed {seed}: {e}') from None
    families, rates = tune.validated_on
    grid = [('training_families', f, tune.rate) for f in tune.trained_on] + [
        ('validation_families', f, r) for f in families for r in rates]
    for key, family, rate in grid:
        try:
            tune.experiment({r.name: r.low for r in ranges}, training[0], 'check', family, rate)
        except ConfigError as e:
            raise ConfigError(f'{key}: {family} at {rate:g} Hz: {e}') from None


def load_tune(path: Path) -> TuneSpec:
    return load_config(path, parse_tune, 'tune spec')


def score(rows: Sequence[Mapping[str, Any]], weights: Mapping[str, float]
          ) -> Tuple[float, str]:
    """(score, why it is WORST or ''): the mean over the runs of sum_m w_m x measure_m."""
    values = []
    for r in rows:
        if not r.get('ok'):
            return WORST, f'{r.get("name")}: failed ({r.get("culprit")}: ' \
                f'{str(r.get("message"))[:200]})'
        if r.get('fell'):
            return WORST, f'{r.get("name")}: fell'
        missing = [m for m in weights if not isinstance(r.get(m), (int, float)) or
                   not math.isfinite(r[m])]
        if missing:
            return WORST, f'{r.get("name")}: no {", ".join(missing)}'
        values.append(sum(w * float(r[m]) for m, w in weights.items()))
    return float(sum(values) / len(values)), ''


class Tuner:
    """One study, read top-down: open (the directory's lock, the study in its storage), run
    the trials the study still lacks, validate its best on the held-out seeds, report, close.
    """

    def __init__(self, spec: TuneSpec, out: Path, jobs: int = 1, composed: bool = True,
                 storage: Optional[str] = None, log: Callable[[str], None] = print,
                 fast: bool = False, runner: Optional[Callable[..., List[Any]]] = None,
                 fast_validation: bool = False) -> None:
        """fast: the trials' runs stepped in one process (fast.py: the graph's measures,
        exactly, without its bags); the validation runs the graph unless fast_validation.
        runner: run_many's interface (the local pool by default; distributed.RayRunner),
        closed with the study."""
        from hexapod_bringup.pool import run_many
        self.spec, self.out, self.jobs, self.composed = spec, Path(out), jobs, composed
        self.fast_validation = fast_validation
        self.fast, self.runner = fast, runner or run_many
        self._pool = None
        self._lock = None
        if fast:
            from .fast import check_supported
            check_supported(spec.base_experiment)
        self.storage = storage or spec.storage or self._default_storage()
        self._storage_key = '--storage' if storage else 'storage' if spec.storage else \
            'the study\'s storage'
        self.log = log
        self.study = None

    # -- open ----------------------------------------------------------------------------
    # a running trial beats Optuna's heartbeat every HEARTBEAT_S; one silent for GRACE_S is
    # dead (its process was killed) and is run again
    HEARTBEAT_S, GRACE_S = 2, 6

    def open(self) -> None:
        import optuna
        from .lock import DirectoryLock
        self._lock = DirectoryLock(self.out, 'tune', self.log)
        self._lock.acquire()            # before anything in the directory is touched
        optuna.logging.set_verbosity(optuna.logging.WARNING)
        self.study = optuna.create_study(study_name=self.spec.name, storage=self._rdb(),
                                         direction='minimize', load_if_exists=True)
        # seeded, and on a resume seeded on from the trials the study has: a resumed study
        # does not draw its first values again
        seed = self.spec.sampler_seed + len(self.study.trials)
        self.study.sampler = optuna.samplers.TPESampler(seed=seed) \
            if self.spec.sampler == 'tpe' else optuna.samplers.CmaEsSampler(seed=seed)
        recorded = self.study.user_attrs.get('spec')
        if recorded is None:
            self.study.set_user_attr('spec', self._spec_record())
        elif recorded != self._spec_record():
            raise ConfigError(f'the study {self.spec.name!r} in {self.storage} was made by '
                              'another spec (its parameters, objective or seeds differ); give '
                              'another name or --out')
        (self.out / 'spec.json').write_text(json.dumps(self._spec_record(), indent=1))
        self._rerun_interrupted()

    def _rerun_interrupted(self) -> None:
        """Enqueue again, with their parameters, the trials a killed study left unfinished
        (Optuna's retry callback: a trial is counted once, when its re-run ends): one left
        running whose heartbeat stopped (SIGKILL; waited for up to its grace period, a live
        worker's keeps beating), and one failed by an interruption, not by its own code
        (Ctrl-C: no 'error')."""
        import time
        import warnings
        import optuna
        from optuna.storages import fail_stale_trials
        from optuna.trial import TrialState
        deadline = time.monotonic() + self.GRACE_S + 2 * self.HEARTBEAT_S + 1
        with warnings.catch_warnings():
            warnings.simplefilter('ignore', optuna.exceptions.ExperimentalWarning)
            while True:
                fail_stale_trials(self.study)   # a stale one is enqueued by the callback
                running = self.study.get_trials(False, states=(TrialState.RUNNING,))
                if not running or time.monotonic() > deadline:
                    break
                time.sleep(0.2)
        trials = self.study.get_trials(False)
        retried = {n for t in trials for n in t.system_attrs.get('retry_history', [])}
        for t in trials:
            if t.state == TrialState.FAIL and 'error' not in t.user_attrs and \
                    t.number not in retried:
                self._retry(self.study, t)
                self.log(f'trial {t.number} was interrupted: run again with its parameters')

    def _rdb(self):
        """The study's Optuna storage; ConfigError naming the option when Optuna cannot open
        it (not a URL, an unknown database, a missing directory, a driver not installed)."""
        import warnings
        import optuna
        import sqlalchemy.exc
        try:
            with warnings.catch_warnings():     # (the heartbeat is experimental in Optuna 5)
                warnings.simplefilter('ignore', optuna.exceptions.ExperimentalWarning)
                self._retry = optuna.storages.RetryHeartbeatStaleTrialCallback()
                return optuna.storages.RDBStorage(
                    self.storage, heartbeat_interval=self.HEARTBEAT_S,
                    grace_period=self.GRACE_S, heartbeat_stale_trial_callback=self._retry)
        except (sqlalchemy.exc.SQLAlchemyError, ImportError, ValueError) as e:
            why = (str(e).strip().splitlines() or [type(e).__name__])[0]
            raise ConfigError(f'{self._storage_key} {self.storage}: Optuna cannot open it '
                              f'({why})') from None

    def _spec_record(self) -> Dict[str, Any]:
        s = self.spec
        return dict(base=s.base, family=s.family, duration=s.duration, rate=s.rate,
                    training_seeds=s.training_seeds, held_out_seeds=s.held_out_seeds,
                    sampler=s.sampler, sampler_seed=s.sampler_seed,
                    parameters={r.name: [r.low, r.high, r.log] for r in s.parameters},
                    objective=s.objective, **({'training_families': s.training_families}
                                              if s.training_families else {}))

    # -- trials --------------------------------------------------------------------------
    def completed(self) -> int:
        """The trials finished: scored, or failed by their own code (an interrupted one is
        not: it is run again)."""
        from optuna.trial import TrialState
        return sum(1 for t in self.study.trials if t.state == TrialState.COMPLETE or (
            t.state == TrialState.FAIL and 'error' in t.user_attrs))

    def optimize(self, trials: Optional[int] = None) -> None:
        """Run trials until the study has `trials` (the spec's by default) finished ones."""
        todo = (trials or self.spec.trials) - self.completed()
        if todo > 0:
            self.study.optimize(self._objective, n_trials=todo, catch=(Exception,))

    def _sample(self, trial) -> Dict[str, Any]:
        return {r.name: (trial.suggest_int(r.name, int(r.low), int(r.high), log=r.log)
                         if r.integer else trial.suggest_float(r.name, r.low, r.high, log=r.log))
                for r in self.spec.parameters}

    def _objective(self, trial) -> float:
        values = self._sample(trial)
        try:
            rows = self.run(values, self.spec.training_seeds,
                            f'trials/trial_{trial.number:04d}')
        except Exception as e:      # the trial failed (a study goes on; not an interruption)
            trial.set_user_attr('error', f'{type(e).__name__}: {e}'[:300])
            raise
        value, why = score(rows, self.spec.objective)
        trial.set_user_attr('runs', [{k: r.get(k) for k in ('name', 'ok', 'fell', *self.spec
                                                            .objective)} for r in rows])
        if why:
            trial.set_user_attr('worst', why)
        self.log(f'trial {trial.number}: {value:.4g}' + (f' ({why})' if why else '') + ' ' +
                 ', '.join(f'{k} {v:.4g}' for k, v in values.items()))
        return value

    def run(self, values: Mapping[str, Any], seeds: Sequence[int], where: str
            ) -> List[Dict[str, Any]]:
        """The base case with `values` on the family at each seed: their result rows."""
        from hexapod_bringup.pool import run_many
        from .campaign import execute, fast_row
        from .campaign_spec import PlannedRun
        runs = []
        families = self.spec.trained_on
        for k, family in enumerate(families):
            for seed in seeds:
                name = f's{seed}' if len(families) == 1 else f'f{k}_s{seed}'
                exp = self.spec.experiment(values, seed, name, family)
                run = PlannedRun('', exp.name, family, seed, 'trial', self.spec.rate, exp)
                runs.append((run, self._fresh(self.out / where / exp.name)))
        if self.fast and self.runner is run_many and self.jobs > 1:
            rows = list(self._fast_pool().map(fast_row, *zip(*runs)))
        else:
            rows = self.runner(runs, self.jobs, composed=self.composed, progress=False,
                               fn=fast_row if self.fast else execute,
                               on_done=lambda k, row: None)
        if any(r is None for r in rows):
            raise KeyboardInterrupt('a run was interrupted')
        return rows

    def _fast_pool(self):
        """The worker processes of --fast trials, started once for the study (a process
        spawned per trial would cost more than its in-process runs)."""
        if self._pool is None:
            import concurrent.futures as cf
            import functools
            import multiprocessing as mp
            import os
            from hexapod_interface.ros_interface import die_with_parent
            # a worker dies with the study, however it ends (SIGKILL too)
            self._pool = cf.ProcessPoolExecutor(
                self.jobs, mp_context=mp.get_context('spawn'),
                initializer=functools.partial(die_with_parent, os.getpid()))
        return self._pool

    @staticmethod
    def _fresh(bag: Path) -> Path:
        """`bag`, or beside it when a killed study left one there (never overwritten)."""
        k, path = 1, bag
        while path.exists() or path.with_name(path.name + '.logs').exists():
            path, k = bag.with_name(f'{bag.name}.{k}'), k + 1
        return path

    # -- validation ----------------------------------------------------------------------
    def best_experiment(self) -> Path:
        """The best trial's values as a ready experiment YAML (out/best.yaml)."""
        import yaml
        from optuna.trial import TrialState
        if not any(t.state == TrialState.COMPLETE for t in self.study.trials):
            failed = [t for t in self.study.trials if 'error' in t.user_attrs]
            raise RuntimeError(f'no trial of the study {self.spec.name} finished: '
                               f'{len(failed)} failed' + (f' (trial {failed[0].number}: '
                                                          f'{failed[0].user_attrs["error"]})'
                                                          if failed else ''))
        best = self.study.best_trial
        exp = self.spec.experiment(best.params, self.spec.held_out_seeds[0],
                                   f'{self.spec.name}_best')
        d = exp.to_dict()
        d.pop('record', None)            # a full bag when it is run for itself
        d.update(scene=self.spec.family, description=(
            f'{self.spec.base} tuned by the study {self.spec.name} on {self.spec.family} '
            f'(trial {best.number}, score {best.value:.4g} over seeds '
            f'{self.spec.training_seeds}): ' + ', '.join(f'{k} {v:.6g}' for k, v in
                                                         best.params.items())))
        path = self.out / 'best.yaml'
        path.write_text(yaml.safe_dump(d, sort_keys=False))
        load_experiment(path)            # it loads as it is written
        return path

    def validate(self, best: Path) -> List[Dict[str, Any]]:
        """The base case and the best on the held-out seeds, a campaign of two cases (its
        directory out/validation, resumable like any campaign's)."""
        from hexapod_bringup.orchestrator import code_revision
        from .campaign import execute, fast_execute
        from .campaign_spec import Campaign
        from .results import append_result, pending, read_results, write_table
        s = self.spec
        families, rates = s.validated_on
        camp = Campaign(f'{s.name}_{VALIDATION}', s.duration, list(s.held_out_seeds),
                        families, [s.base, str(best)], rates, '',
                        {s.base: s.base_experiment, str(best): load_experiment(best)})
        root = self.out / VALIDATION
        root.mkdir(parents=True, exist_ok=True)
        plan = camp.plan(code_revision())
        todo = pending(plan, read_results(root))

        def done(k: int, row: Optional[Dict[str, Any]]) -> None:
            if row is not None:
                append_result(root, row)
                self.log(f'validation {row["name"]}: {"ok" if row["ok"] else "FAILED"}'
                         f'{" (fell)" if row.get("fell") else ""}')
        self.runner([(r, root / 'runs' / r.name) for r in todo], self.jobs,
                    composed=self.composed, progress=False,
                    fn=fast_execute if self.fast_validation else execute, on_done=done)
        results = read_results(root)
        write_table(root, plan, results)
        rows = [dict(results[r.key], case='best' if r.case == str(best) else r.case)
                for r in plan if r.key in results]
        return rows

    # -- report --------------------------------------------------------------------------
    def report(self, rows: Sequence[Mapping[str, Any]]) -> Path:
        """out/report.md: the study, its best, the importances, the history plot and the
        held-out comparison (paired, intervals, Holm)."""
        import optuna
        from optuna.trial import TrialState
        from .campaign_report import compare_cases, COMPARED, PAIRED_CELL
        study, s = self.study, self.spec
        trials = study.trials
        done = [t for t in trials if t.state == TrialState.COMPLETE]
        failed = [t for t in trials if t.state == TrialState.FAIL and 'error' in t.user_attrs]
        interrupted = [t for t in trials if t.state == TrialState.FAIL and
                       'error' not in t.user_attrs]
        worst = [t for t in done if t.value >= WORST]
        plot = self._history_plot(done)
        try:
            importances = optuna.importance.get_param_importances(study) if len(
                [t for t in done if t.value < WORST]) >= 2 else {}
        except (RuntimeError, ValueError) as e:
            importances = {f'(not computed: {e})': float('nan')}
        best = study.best_trial
        families, rates = s.validated_on
        trained = ', '.join(f'`{f}`' for f in s.trained_on)
        lines = [f'# Tuning study {s.name}', '', s.description, '',
                 f'`{s.base}` trained on {trained}, {s.duration:g} s at {s.rate:g} Hz; sampler '
                 f'{s.sampler} (seed {s.sampler_seed}); {len(trials)} trials ({len(done)} '
                 f'complete, {len(worst)} of them scored worst: a run fell or failed; '
                 f'{len(failed)} failed; {len(interrupted)} interrupted and run again); '
                 f'storage `{self._published_storage()}`. Objective (minimised, the '
                 'mean over the training seeds ' + f'{s.training_seeds}): ' + ' + '.join(
                     f'{w:g} x {m}' for m, w in s.objective.items()) + '.', '',
                 f'## Best: trial {best.number}, score {best.value:.4g}', '',
                 '| parameter | range | best |', '| --- | --- | ---: |']
        lines += [f'| {r.name} | [{r.low:g}, {r.high:g}]{" log" if r.log else ""} | '
                  f'{best.params[r.name]:.5g} |' for r in s.parameters]
        lines += ['', 'Ready to run: [best.yaml](best.yaml) (`hexapod run best.yaml` in this '
                  'directory).', '', '## Parameter importances (fANOVA)', '',
                  '| parameter | importance |', '| --- | ---: |']
        lines += [f'| {k} | {v:.3f} |' for k, v in importances.items()] or ['| - | - |']
        lines += ['', f'![history]({plot.name})', '',
                  f'## Held out: best against {s.base} on seeds {s.held_out_seeds}', '',
                  'On ' + ', '.join(f'`{f}`' for f in families) + ' at ' +
                  ', '.join(f'{r:g}' for r in rates) + ' Hz: where the tuned parameters hold '
                  f'and where they lose to {s.base} (falls; progress: a stall).', '',
                  f'(on the seed: best - base, {PAIRED_CELL}; falls [Wilson 95 %])', '']
        lines += compare_cases(rows, s.base, 'best', COMPARED + tuple(
            m for m in s.objective if m not in COMPARED)) if rows else ['(not run)']
        path = self.out / 'report.md'
        path.write_text('\n'.join(lines) + '\n')
        return path

    def _published_storage(self) -> str:
        """The storage as the report names it: the default by its file name in the study's
        directory, a URL without its password."""
        from sqlalchemy.engine import make_url
        if self.storage == self._default_storage():
            return 'study.db'
        return make_url(self.storage).render_as_string(hide_password=True)

    def _default_storage(self) -> str:
        return f'sqlite:///{(self.out / "study.db").resolve()}'

    def _history_plot(self, done) -> Path:
        import matplotlib
        matplotlib.use('Agg')
        import matplotlib.pyplot as plt
        import numpy as np
        fig, ax = plt.subplots(figsize=(6.4, 3.4))
        ok = [(t.number, t.value) for t in done if t.value < WORST]
        bad = [t.number for t in done if t.value >= WORST]
        if ok:
            n, v = np.array(ok).T
            ax.plot(n, v, 'o', ms=4, label='trial')
            ax.step(n, np.minimum.accumulate(v), where='post', label='best so far')
        for k, x in enumerate(bad):
            ax.axvline(x, color='C3', alpha=0.3, lw=1,
                       label='fell / failed' if k == 0 else None)
        ax.set_xlabel('trial')
        ax.set_ylabel('score (lower is better)')
        ax.set_title(f'{self.spec.name}: optimisation history', fontsize=9)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7)
        fig.tight_layout()
        path = self.out / 'history.png'
        fig.savefig(path, dpi=110)
        plt.close(fig)
        return path

    # -- close ---------------------------------------------------------------------------
    def close(self) -> None:
        """The study's workers, its runner (a Ray of its own shut down) and its directory's
        lock, whatever state the study is in."""
        if self._pool is not None:
            self._pool.shutdown()
            self._pool = None
        getattr(self.runner, 'close', lambda: None)()
        if self._lock is not None:
            self._lock.release()
        self.study = None
