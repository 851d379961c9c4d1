"""The in-process path of studies (hexapod_studies.fast) against the graph it stands for: the
same experiments through the real nodes and through fast.py give the same measures, every
field, on Table 1's five cases on the paper's blocks and on a sample of campaign runs (other
terrains, a noisy robot with latency and a servo model); what it cannot step is refused."""
import math

from hexapod_experiment.experiment import load_experiment, parse_experiment
from hexapod_experiment.experiment import resolve_experiment
import pytest

RUNS = [(f'case{i}', 'paper_blocks', {}) for i in range(1, 6)] + [
    ('case4', 'rough:difficulty=0.75',
     dict(force_noise_n=0.3, sensor_latency_ms=10.0, command_latency_ms=5.0, servo='ax12a')),
    ('case1', 'stairs:direction=0,difficulty=0.5', {})]


def _planned(case, scene, realism, k):
    from hexapod_studies.campaign import PlannedRun
    d = load_experiment(resolve_experiment(case)).to_dict()
    d.update(name=f'{case}_{k}', scene=scene, seed=k, duration=4.0, realism=realism)
    exp = parse_experiment(d)
    return PlannedRun('', exp.name, scene, k, case, exp.control_rate, exp)


def _same(a, b):
    return [k for k in a if k not in ('bag', 'message', 'name', 'key') and not (
        a[k] == b[k] or (isinstance(a[k], float) and math.isnan(a[k]) and math.isnan(b[k])))]


@pytest.mark.ros
def test_fast_runs_measure_what_the_graph_measures(tmp_path, monkeypatch):
    from hexapod_bringup.pool import run_many
    from hexapod_studies.campaign import execute
    from hexapod_studies.fast import fast_row
    # each graph run on a free domain of its own, two at a time, as a campaign's
    monkeypatch.delenv('ROS_DOMAIN_ID', raising=False)
    monkeypatch.setenv('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
    monkeypatch.setenv('ROS_LOG_DIR', str(tmp_path / 'ros_log'))
    runs = [(_planned(c, s, r, k), tmp_path / f'r{k}') for k, (c, s, r) in enumerate(RUNS)]
    graph = run_many(runs, 2, composed=True, progress=False, fn=execute,
                     on_done=lambda k, r: None)
    for (run, bag), g in zip(runs, graph):
        assert g is not None and g['ok'], g
        f = fast_row(run, bag)
        assert f['ok'] and not _same(g, f), (run.name, {k: (g[k], f[k]) for k in _same(g, f)})
        assert g['early_touchdowns'] == f['early_touchdowns'] and g['roll_rms_deg'] > 0


@pytest.mark.parametrize('change,words', [
    (dict(posture=dict(posture_control=True)), 'posture control'),
    (dict(guard=dict(tip_over_guard=True)), 'tip-over guard'),
    (dict(start_pose='lying'), 'a lying start'), (dict(live_parameters=True), 'live'),
    (dict(mode='realtime'), 'realtime mode')])
def test_what_fast_cannot_step_is_refused(change, words):
    from hexapod_studies.fast import FastRun, Unsupported
    d = load_experiment(resolve_experiment('case4')).to_dict()
    d.update(change)
    with pytest.raises(Unsupported, match=words):
        FastRun(parse_experiment(d))
