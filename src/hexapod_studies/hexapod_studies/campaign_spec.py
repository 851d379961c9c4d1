"""A campaign: terrain families x seeds x controller cases x control rates, run and recorded,
resumable; no ROS in the planning and bookkeeping (the runs go through the orchestrator).

    name: beyond_paper
    duration: 20.0                 # sim s per run
    seeds: 10                      # 0..9, or a list [0, 3, 7]
    families:                      # scene specs (a block list: a spec has commas)
      - rough:difficulty=0.5
      - stairs:direction=0,difficulty=0.5
    cases: [case1, case2, case3, case4, case5]   # shipped experiment names or YAML files
    rates: [20.0]                  # control rates (Hz)
    conditions:                    # optional: the same runs under other conditions, each
      ideal: {}                    # a label and the experiment sections it changes in
      noise_0.3: {realism: {force_noise_n: 0.3}}           # every case (merged into the
      threshold_2: {legs: {force_threshold: 2.0}}          # case's own)
    description: what it asks      # free text, in its report

Each run is the case's experiment with the family's scene, the seed, the rate, the duration
and its condition's sections. Its key is a hash of that experiment and of the code revision:
results.jsonl in the campaign directory holds one line per finished run (ok or failed: a
node that died, a robot that fell are outcomes, not errors of the campaign), so a campaign
killed at any point goes on where it stopped, and a code change re-runs what it may change.
runs.csv is the table of every finished run. With --fast each run is stepped in one process
(fast.py: the graph's measures exactly, no bag); one fast.py does not step, or could not
finish, runs on the graph, the reference and the default.
"""
from __future__ import annotations

from dataclasses import dataclass, field
import hashlib
import json
import math
from pathlib import Path
import re
from typing import Any, Callable, Dict, List, Mapping, Sequence, Tuple

from hexapod_experiment.experiment import ConfigError, Experiment, load_config, load_experiment
from hexapod_experiment.experiment import parse_experiment, resolve_experiment, share_directory
from hexapod_experiment.experiment import check_name, shipped_file

SPEC_KEYS = {'name', 'duration', 'seeds', 'families', 'cases', 'rates', 'description',
             'conditions'}
# the experiment sections a condition may change (merged into each case's)
CONDITION_SECTIONS = ('gait', 'legs', 'posture', 'guard', 'realism', 'bridge', 'estimator')


def campaigns_dir() -> Path:
    """Where the shipped campaign specs are (config/campaigns of this package)."""
    return share_directory('hexapod_studies', 'config/campaigns', __file__)


def resolve_campaign(name: str) -> Path:
    """A campaign YAML, or a shipped campaign's name (beyond_paper, difficulty, table1)."""
    return shipped_file(name, campaigns_dir())


@dataclass(frozen=True)
class PlannedRun:
    key: str
    name: str
    family: str
    seed: int
    case: str
    rate: float
    experiment: Experiment = field(compare=False, hash=False)
    condition: str = ''             # its label ('': the campaign has no conditions)


@dataclass
class Campaign:
    name: str
    duration: float
    seeds: List[int]
    families: List[str]
    cases: List[str]
    rates: List[float]
    description: str = ''
    case_experiments: Dict[str, Experiment] = field(default_factory=dict)
    # label -> the sections it changes; empty: one condition, the cases as they are
    conditions: Dict[str, Dict[str, Dict[str, Any]]] = field(default_factory=dict)

    def plan(self, revision: str) -> List[PlannedRun]:
        """Every run of the campaign, in a stable order: rate, seed, family, condition, case
        (the cases of one terrain and seed next to each other; a campaign stopped early has
        whole seeds of every terrain, the first rate first)."""
        runs = []
        for rate in self.rates:
            for seed in self.seeds:
                for family in self.families:
                    for cond in self.conditions or ['']:
                        for case in self.cases:
                            exp = self._experiment(case, family, seed, rate, cond)
                            key = run_key(exp, revision, case, cond)
                            runs.append(PlannedRun(key, exp.name, family, seed, case, rate,
                                                   exp, cond))
        return runs

    def case_label(self, case: str) -> str:
        """A case's short name in its runs' names: a shipped name as it is, a file by its stem
        (numbered where two cases share one)."""
        labels = [_slug(Path(c).stem if c.endswith(('.yaml', '.yml')) else c)
                  for c in self.cases]
        k = self.cases.index(case)
        label = labels[k]
        return label if labels.count(label) == 1 else f'{label}-{labels[:k + 1].count(label)}'

    def _experiment(self, case: str, family: str, seed: int, rate: float,
                    condition: str = '') -> Experiment:
        base = self.case_experiments[case]
        d = base.to_dict()
        d.pop('realism_world', None)          # drawn again for this run's seed
        for section, values in self.conditions.get(condition, {}).items():
            d[section] = {**d.get(section, {}), **values}
        label = f'_{_slug(condition)}' if condition else ''
        d.update(name=f'{_slug(family)}_s{seed}_{rate:g}hz{label}_{self.case_label(case)}',
                 scene=family, seed=seed, control_rate=rate, duration=self.duration)
        return parse_experiment(d, base.source)


def _slug(text: str) -> str:
    return re.sub(r'[^A-Za-z0-9.]+', '-', text).strip('-')


def run_key(exp: Experiment, revision: str, case: str = '', condition: str = '') -> str:
    """Hash of everything that defines a run's result: the experiment (its name aside), the
    code revision, the case and the condition it stands for (two cases, or two conditions,
    with the same experiment are two runs of the campaign). Without a condition the key is
    what it was before conditions existed."""
    d = exp.to_dict()
    d.pop('name', None)
    d.pop('description', None)
    what = {'experiment': d, 'revision': revision, 'case': case}
    if condition:
        what['condition'] = condition
    text = json.dumps(what, sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def _list(spec: Mapping[str, Any], key: str, kind: type, where: str) -> list:
    value = spec.get(key)
    if value is None:
        raise ConfigError(f'{where}{key}: missing')
    if not isinstance(value, list) or not value:
        raise ConfigError(f'{where}{key}: must be a non-empty list')
    out = []
    for v in value:
        if kind is float:
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) \
                    or v <= 0:
                raise ConfigError(f'{where}{key}: {v!r} is not a finite number > 0')
            out.append(float(v))
        elif not isinstance(v, str) or not v:
            raise ConfigError(f'{where}{key}: {v!r} is not a non-empty string')
        else:
            out.append(v)
    if len(set(out)) != len(out):
        raise ConfigError(f'{where}{key}: repeated entries')
    return out


def parse_campaign(spec: Any, resolve_case: Callable[[str], Path]) -> Campaign:
    """A campaign spec, validated before anything runs: unknown keys, families, family
    parameters and cases are refused by name (ConfigError). `resolve_case` finds a case's
    experiment file."""
    if not isinstance(spec, Mapping):
        raise ConfigError('the campaign spec must be a YAML mapping')
    for k in spec:
        if k not in SPEC_KEYS:
            raise ConfigError(f'{k}: unknown key; known keys: {", ".join(sorted(SPEC_KEYS))}')
    name = spec.get('name')
    if not isinstance(name, str) or not name:
        raise ConfigError('name: must be a non-empty string')
    check_name(name)                # it names the campaign's directory
    description = spec.get('description', '')
    if not isinstance(description, str):
        raise ConfigError(f'description: must be a string, got {description!r}')
    duration = spec.get('duration', 30.0)
    if isinstance(duration, bool) or not isinstance(duration, (int, float)) or \
            not math.isfinite(duration) or duration <= 0:
        raise ConfigError(f'duration: must be a finite number > 0, got {duration!r}')
    seeds = _seeds(spec.get('seeds', 1))
    families = _families(spec)
    cases = _list(spec, 'cases', str, '')
    rates = _rates(spec)
    experiments = {}
    for case in cases:
        try:
            experiments[case] = load_experiment(resolve_case(case))
        except ConfigError as e:
            raise ConfigError(f'cases: {case}: {e}') from None
    camp = Campaign(name, float(duration), seeds, families, cases, rates,
                    description, experiments, _conditions(spec.get('conditions')))
    _check_runs(camp)
    return camp


def _seeds(seeds: Any) -> List[int]:
    """seeds: a count (0..n-1) or a list of integers >= 0."""
    if isinstance(seeds, int) and not isinstance(seeds, bool):
        if seeds < 1:
            raise ConfigError(f'seeds: must be >= 1, got {seeds}')
        return list(range(seeds))
    if not (isinstance(seeds, list) and seeds and all(
            isinstance(s, int) and not isinstance(s, bool) and s >= 0 for s in seeds)):
        raise ConfigError('seeds: must be a count >= 1 or a list of integers >= 0')
    return list(seeds)


def _families(spec: Mapping[str, Any]) -> List[str]:
    """families: scene specs, each a distinct terrain that names its runs apart."""
    from hexapod_description.scenes import parse_scene_spec
    families = _list(spec, 'families', str, '')
    terrains: Dict[Any, str] = {}
    for f in families:
        try:
            family, params = parse_scene_spec(f)
        except ValueError as e:
            raise ConfigError(f'families: {e}') from None
        same = terrains.setdefault((family, tuple(sorted(params.items()))), f)
        if same != f:
            raise ConfigError(f'families: {same!r} and {f!r} are the same terrain')
        slug = _slug(f)
        if any(_slug(g) == slug for g in families[:families.index(f)]):
            raise ConfigError(f'families: {f!r} names its runs like another family ({slug})')
    return families


def _rates(spec: Mapping[str, Any]) -> List[float]:
    """rates (default 20 Hz), each naming its runs apart."""
    rates = _list(spec, 'rates', float, '') if 'rates' in spec else [20.0]
    labels = [f'{r:g}' for r in rates]
    for r, label in zip(rates, labels):
        if labels.count(label) > 1:
            raise ConfigError(f'rates: {", ".join(repr(x) for x in rates if f"{x:g}" == label)}'
                              f' would name their runs alike ({label} Hz); give rates apart')
    return rates


def _check_runs(camp: Campaign) -> None:
    """Every run's experiment must be valid: each rate (e.g. its period), and every
    condition on every case."""
    first = camp.families[0], camp.seeds[0]
    for rate in camp.rates:
        camp._experiment(camp.cases[0], *first, rate)
    for cond in camp.conditions:
        for case in camp.cases:
            try:
                camp._experiment(case, *first, camp.rates[0], cond)
            except ConfigError as e:
                raise ConfigError(f'conditions.{cond}: {case}: {e}') from None


def _conditions(spec: Any) -> Dict[str, Dict[str, Dict[str, Any]]]:
    """conditions: label -> {section: {key: value}}, the sections those of an experiment a
    condition may change (ConfigError naming the label or the section)."""
    if spec is None:
        return {}
    if not isinstance(spec, Mapping) or not spec:
        raise ConfigError('conditions: must be a non-empty mapping of label: sections')
    out: Dict[str, Dict[str, Dict[str, Any]]] = {}
    slugs: Dict[str, str] = {}
    for label, sections in spec.items():
        if not isinstance(label, str) or not re.fullmatch(r'[A-Za-z0-9][A-Za-z0-9._+-]*',
                                                          label):
            raise ConfigError(f'conditions: {label!r} is not a label (letters, digits and '
                              '. _ + -: it names its runs)')
        if _slug(label) in slugs:
            raise ConfigError(f'conditions: {label!r} names its runs like {slugs[_slug(label)]!r}')
        slugs[_slug(label)] = label
        sections = {} if sections is None else sections
        if not isinstance(sections, Mapping):
            raise ConfigError(f'conditions.{label}: must be a mapping of sections')
        for sec, values in sections.items():
            if sec not in CONDITION_SECTIONS:
                raise ConfigError(f'conditions.{label}.{sec}: not a section a condition may '
                                  f'change; those: {", ".join(CONDITION_SECTIONS)}')
            if not isinstance(values, Mapping):
                raise ConfigError(f'conditions.{label}.{sec}: must be a mapping')
        out[label] = {sec: dict(v) for sec, v in sections.items()}
    return out


def load_campaign(path: Path, resolve_case: Callable[[str], Path] = resolve_experiment
                  ) -> Campaign:
    return load_config(path, lambda data: parse_campaign(data, resolve_case),
                       'campaign spec')


# A campaign's run, 2 at a time on 2 cores, as the shipped campaigns took (least squares over
# the wall times of 1,002 runs in docs/studies: beyond_paper, difficulty, posture_100hz,
# posture_slopes, realism_claims): TICK_S per control tick whatever the rate, PHYSICS_S of
# MuJoCo per sim second and STARTUP_S per run (processes, discovery, the bag closed and
# measured). One run alone (benchmarks/bench_profile.py: 0.0045, 0.03, 1.5) was 1.4-2.7 x
# less: the start, the stop and the measures were not counted, nor two runs sharing 2 cores.
TICK_S, PHYSICS_S, STARTUP_S = 0.0055, 0.03, 6.0
FAST_SPEEDUP = 4.0   # a --fast run against the graph's (tune_<family>: 4 min a study)
REPORT_S = 5.0       # a campaign's report at its end (figures and tables), measured


def estimate_seconds(runs: Sequence[PlannedRun], jobs: int, fast: bool = False) -> float:
    """Wall seconds the runs should take, `jobs` at a time (run_seconds each: TICK_S per
    control tick, PHYSICS_S per sim second, STARTUP_S per run); FAST_SPEEDUP times less with
    `fast`; and the report at the end, REPORT_S."""
    total = sum(run_seconds(r.experiment.duration, r.rate) for r in runs)
    return total / max(jobs, 1) / (FAST_SPEEDUP if fast else 1.0) + REPORT_S


def run_seconds(duration: float, rate: float) -> float:
    return duration * (rate * TICK_S + PHYSICS_S) + STARTUP_S


def campaign_seconds(camp: Campaign, jobs: int, fast: bool = False) -> float:
    """estimate_seconds of every run of `camp`, from its counts (no run planned: a spec of a
    million runs is estimated at once)."""
    per_rate = len(camp.families) * len(camp.seeds) * len(camp.cases) * \
        max(len(camp.conditions), 1)
    return sum(per_rate * run_seconds(camp.duration, r) for r in camp.rates) / max(
        jobs, 1) / (FAST_SPEEDUP if fast else 1.0) + REPORT_S


def tune_seconds(trials: int, training_seeds: int, held_out_seeds: int, duration: float,
                 rate: float, jobs: int, fast: bool = False,
                 validation: Sequence[Tuple[int, float]] = (),
                 fast_validation: bool = False) -> float:
    """Wall seconds of a tuning study: its trials one after the other, each its training
    runs (training_seeds: their number) `jobs` at a time (so 3 seeds on 2 jobs take two runs'
    time), `fast` or on the graph, then the validation: the base and the best on every
    held-out seed, on the graph unless fast_validation; `validation`: (families, rate) of each
    validation rate (default: one family at `rate`)."""
    jobs = max(jobs, 1)
    rounds = math.ceil(training_seeds / jobs)
    out = trials * rounds * run_seconds(duration, rate) / (FAST_SPEEDUP if fast else 1.0)
    for families, r in validation or [(1, rate)]:
        out += math.ceil(2 * held_out_seeds * families / jobs) * run_seconds(duration, r) / (
            FAST_SPEEDUP if fast_validation else 1.0)
    return out


def minutes(seconds: float) -> str:
    """A duration as a person reads it: '40 s', '12 min', '3.5 h'."""
    if seconds < 90:
        return f'{seconds:.0f} s'
    if seconds < 5400:
        return f'{seconds / 60:.0f} min'
    return f'{seconds / 3600:.1f} h'
