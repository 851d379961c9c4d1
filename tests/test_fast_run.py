"""The in-process path of studies (hexapod_studies.fast) against the graph it stands for: the
same experiments through the real nodes (composed, recorded) and through fast.py give the
same run, tick by tick and bit for bit (every leg's state and joint targets, the torso's
ground-truth pose, the planner's status) and so the same measures, every field: on every
shipped experiment that runs in lockstep (Table 1's five cases, posture control, the height
loop, the flat demo), a lying start that stands up, the tip-over guard, other terrains and a
noisy, late robot with a servo model. What it cannot step is refused."""
import array
import dataclasses
import math
import os
import subprocess
import sys

from hexapod_experiment.experiment import load_experiment, parse_experiment
from hexapod_experiment.experiment import resolve_experiment, shipped_names, experiments_dir
from hexapod_experiment.experiment import TABLE1
import pytest

LOCKSTEP = [n for n in shipped_names(experiments_dir())
            if load_experiment(resolve_experiment(n)).mode == 'lockstep']
RUNS = [(name, None, {}, {}) for name in sorted(LOCKSTEP, key=lambda n: n not in TABLE1)] + [
    ('case4', 'rough:difficulty=0.75',
     dict(force_noise_n=0.3, sensor_latency_ms=10.0, command_latency_ms=5.0, servo='ax12a'),
     {}),
    ('case1', 'stairs:direction=0,difficulty=0.5', {}, {}),
    ('case4_posture', 'slope:difficulty=0.8', dict(push_time=1.5, push_force_n=20.0,
                                                   push_duration=0.2),
     dict(guard=dict(tip_over_guard=True))),
    ('case4_posture', 'flat', {}, dict(start_pose='lying', duration=8.0)),
    ('case4_reflexes', 'obstacles:difficulty=1.0', {}, dict(duration=8.0, seed=1)),  # a strike
]
SWEEP_S = 3           # the sweep's runs, seconds
COMPARED = ['/body/pose', '/diagnostics', '/odom'] + [
    f'/legs/{leg}/state' for leg in ('lf', 'lm', 'lr', 'rf', 'rm', 'rr')]


def _planned(case, scene, realism, change, k):
    from hexapod_studies.campaign_spec import PlannedRun
    d = load_experiment(resolve_experiment(case)).to_dict()
    d.update(name=f'{case}_{k}', seed=k, duration=3.0, realism=realism)
    if scene:
        d['scene'] = scene
    d.update(change)
    exp = parse_experiment(d)
    return PlannedRun('', exp.name, exp.scene, k, case, exp.control_rate, exp)


def _differ(a, b):
    return [k for k in a if k not in ('bag', 'message', 'name', 'key') and not (
        a[k] == b[k] or (isinstance(a[k], float) and math.isnan(a[k]) and math.isnan(b[k])))]


def _fields(msg):
    """A message's content as plain values (its type's fields, recursively), so that the
    classes rosbags decodes a bag into and the rosidl ones the cores' messages are compare
    alike (a byte is a number, an array a list)."""
    if isinstance(msg, (bytes, bytearray)):
        return msg[0] if len(msg) == 1 else list(msg)
    if isinstance(msg, (list, tuple, array.array)) or type(msg).__name__ == 'ndarray':
        return [_fields(x) for x in msg]
    if hasattr(msg, 'get_fields_and_field_types'):
        return {n: _fields(getattr(msg, n)) for n in msg.get_fields_and_field_types()}
    if dataclasses.is_dataclass(msg):
        return {f.name: _fields(getattr(msg, f.name)) for f in dataclasses.fields(msg)
                if not f.name.startswith('__') and not f.name.isupper()}   # (constants)
    return int(msg) if isinstance(msg, bool) else msg


@pytest.fixture(scope='module')
def sweep(tmp_path_factory):
    """The README's main command, shortened to 3 s: Table 1's five cases on the graph
    (composed, two at a time), its bags and report; the sweep's test reads them and the
    fast path is compared with them (one graph run per case for both)."""
    root = tmp_path_factory.mktemp('bags')
    env = {k: v for k, v in os.environ.items() if k != 'ROS_DOMAIN_ID'}
    out = subprocess.run([sys.executable, '-m', 'hexapod_cli.cli', '-q', '--bags-dir',
                          str(root), 'sweep', '--duration', str(SWEEP_S), '--jobs', '2'],
                         env=env, capture_output=True, text=True, timeout=600)
    assert out.returncode == 0, out.stdout + out.stderr
    [bags] = root.glob('sweep_*')
    return bags


@pytest.mark.ros
def test_the_sweep_end_to_end(sweep):
    """Five cases, every run complete, the report."""
    from hexapod_bringup.graph import tick_topics
    from hexapod_interface.topics import graph_types
    from hexapod_recording.bag import message_stamps
    from hexapod_recording.ticks import incomplete_ticks
    report = (sweep / 'report' / 'report.md').read_text()
    for case in TABLE1:
        assert f'| {case} (' in report
        stamps = list(message_stamps(sweep / case))
        assert len([s for t, s in stamps if t == '/clock']) == SWEEP_S * 20 + 1
        assert incomplete_ticks(stamps, tick_topics(list(graph_types()))) == []


def _graph_run(k, tmp_path, monkeypatch, request):
    """Run k of RUNS on the graph: (its planned run, bag, campaign row); Table 1's cases
    are the sweep's runs, the others run here (composed, on a free domain, as a campaign's)."""
    from hexapod_cli.cli import overridden
    from hexapod_studies.campaign import execute
    from hexapod_studies.campaign_spec import PlannedRun
    from hexapod_studies.report import load_run
    from hexapod_studies.results import result_row
    case, scene, realism, change = RUNS[k]
    if case in TABLE1 and scene is None:
        bag = request.getfixturevalue('sweep') / case
        exp = overridden(load_experiment(resolve_experiment(case)), duration=SWEEP_S)
        run = PlannedRun('', exp.name, exp.scene, exp.seed, case, exp.control_rate, exp)
        return run, bag, result_row(run, True, '', '', str(bag),
                                    load_run(bag, settle=0.5).metrics.as_dict())
    monkeypatch.delenv('ROS_DOMAIN_ID', raising=False)
    monkeypatch.setenv('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
    monkeypatch.setenv('ROS_LOG_DIR', str(tmp_path / 'ros_log'))
    run, bag = _planned(case, scene, realism, change, k), tmp_path / f'r{k}'
    return run, bag, execute(run, bag)


@pytest.mark.ros
@pytest.mark.parametrize('k', range(len(RUNS)), ids=[
    '-'.join(str(x) for x in (r[0], r[1]) if x) + ('-realism' if r[2] else '') +
    ''.join(f'-{c}' for c in r[3]) for r in RUNS])
def test_fast_runs_are_the_graphs_runs_bit_for_bit(k, tmp_path, monkeypatch, request):
    from hexapod_recording.bag import decode_topics
    from hexapod_studies.campaign import fast_row
    from hexapod_studies.fast import FastRun
    run, bag, g = _graph_run(k, tmp_path, monkeypatch, request)
    assert g is not None and g['ok'], g
    f = fast_row(run, bag)
    assert f['ok'] and not _differ(g, f), (run.name, {k: (g[k], f[k]) for k in _differ(g, f)})
    assert g['early_touchdowns'] == f['early_touchdowns'] and g['roll_rms_deg'] > 0
    recorded = decode_topics(bag, COMPARED)
    stepped, _ = FastRun(run.experiment).run()
    for topic in COMPARED:
        want = [(ns, _fields(m)) for ns, m in recorded[topic]
                if topic != '/diagnostics' or m.status[0].name == 'gait_planner']
        got = [(ns, _fields(m)) for ns, m in stepped[topic]]
        assert len(want) == len(got) and want == got, (run.name, topic)
    exp = run.experiment
    assert len(stepped['/legs/lf/state']) == round(exp.duration * exp.control_rate) + 1


@pytest.mark.parametrize('change,words', [
    (dict(live_parameters=True), 'live'), (dict(mode='realtime'), 'realtime mode')])
def test_what_fast_cannot_step_is_refused(change, words):
    from hexapod_studies.fast import FastRun, Unsupported
    d = load_experiment(resolve_experiment('case4')).to_dict()
    d.update(change)
    with pytest.raises(Unsupported, match=words):
        FastRun(parse_experiment(d))
