"""Experiment configs (no ROS)."""
import re

from hexapod_experiment.experiment import ConfigError, load_experiment, parse_experiment
from hexapod_bringup.graph import graph_commands, graph_parameters
import pytest

from hexapod_experiment.experiment import experiments_dir


def test_shipped_table1_configs():
    cases = {}
    for i in range(1, 6):
        exp = load_experiment(experiments_dir() / f'case{i}.yaml')
        cases[i] = (exp.legs['adaptive'], exp.legs['omega_n'], exp.legs['zeta'])
        assert exp.scene == 'paper_blocks' and exp.gait['step_height'] == 0.06
        assert exp.gait['stroke'] == 0.015 and exp.legs['force_threshold'] == 1.0
    assert cases[1][0] is False
    assert [cases[i][1:] for i in range(2, 6)] == [(300, 0.85), (240, 0.85), (300, 0.7),
                                                   (240, 0.7)]


def test_graph_parameters_carry_the_config():
    exp = parse_experiment(dict(name='x', scene='rough:max_height=0.02', seed=7,
                                legs=dict(omega_n=240.0),
                                gait=dict(gait='wave', stance_period=5.0)))
    params = graph_parameters(exp)
    assert params['sim_bridge'][1]['scene'] == 'rough:max_height=0.02,seed=7'
    assert params['leg_rm'][1]['omega_n'] == 240.0 and params['leg_rm'][1]['leg'] == 'rm'
    assert params['gait_planner'][1]['gait'] == 'wave'
    argv = graph_commands(exp)['leg_lf']
    assert '__node:=leg_lf' in argv and 'omega_n:=240.0' in argv and "leg:='lf'" in argv


@pytest.mark.parametrize('data,key', [
    (dict(name='x', gait=dict(stroke='long')), 'gait.stroke'),
    (dict(name='x', bridge=dict(mode='x')), 'bridge.mode'),
    (dict(name='x', record=dict(topics=['joint_states'])), 'record.topics'),
    (dict(name='x', seed=1.5), 'seed'),
    (dict(name='x', driver='dynamixel'), 'mode'),
    (dict(name='x', driver='robot'), 'driver'),
    (dict(name='x', scene='moon'), 'scene'),
    (dict(name='x', scene='rough:hight=1'), 'scene'),
    (dict(name='x', scene='missing.xml'), 'scene'),
    (dict(name='x', gait=dict(gait='ripple', stance_period=1.0)), 'gait'),
    (dict(name='x', legs=dict(force_threshold=1.0, hysteresis=2.0)), 'legs'),
    ([1, 2], 'the config must be a YAML mapping'),
])
def test_bad_configs(data, key):
    # the message starts with the key (a key named inside another key's message is no match)
    with pytest.raises(ConfigError, match=f'^{re.escape(key)}'):
        parse_experiment(data)


def _bad_values(param):
    """Values every node refuses for `param`: outside its bounds, of the wrong type, NaN."""
    d = param.default
    if isinstance(d, bool):
        return [1, 'yes']
    if isinstance(d, str):
        return [5] + (['not-a-choice'] if param.choices else [])
    bad = ['1', float('nan'), float('inf')] if isinstance(d, float) else ['1', 1.5]
    if param.range:
        lo, hi = param.range
        bad += [lo - max(1e-3, abs(lo) * 0.5), hi * 10 + 1]
    return bad


def _every_key():
    from hexapod_experiment.experiment import SECTIONS, TOP_NUMBERS
    for section, params in SECTIONS.items():
        for p in params:
            yield section, p
    for p in TOP_NUMBERS:
        yield None, p


@pytest.mark.parametrize('section,param', list(_every_key()),
                         ids=[f'{s or "top"}.{p.name}' for s, p in _every_key()])
def test_every_config_key_refuses_its_bad_values_by_name(section, param):
    key = f'{section}.{param.name}' if section else param.name
    for value in _bad_values(param):
        data = dict(name='x', **({section: {param.name: value}} if section else
                                 {param.name: value}))
        with pytest.raises(ConfigError, match=f'^{re.escape(key)}: '):
            parse_experiment(data)
    good = dict(name='x', **({section: {param.name: param.default}} if section else
                             {param.name: param.default}))
    parse_experiment(good)      # the default itself is accepted


def test_a_duration_override_is_checked_on_the_command_line():
    import subprocess
    import sys
    for bad in ('-5', 'nan', '1e12'):
        out = subprocess.run([sys.executable, '-m', 'hexapod_cli.cli', 'run', 'case4',
                              '--duration', bad], capture_output=True, text=True, timeout=60)
        assert out.returncode == 2 and 'duration' in out.stderr, out.stderr


def test_params_file_gives_every_node_the_parameters_of_its_config(tmp_path):
    import subprocess
    import sys
    import yaml
    from hexapod_leg_controller.parameters import LEG_PARAMETERS
    out = tmp_path / 'case4.yaml'
    res = subprocess.run([sys.executable, '-m', 'hexapod_cli.cli', 'params', 'case4', '-o',
                          str(out)], capture_output=True, text=True, timeout=60)
    assert res.returncode == 0, res.stderr
    params = yaml.safe_load(out.read_text())
    exp = load_experiment(experiments_dir() / 'case4.yaml')
    assert set(params) == {'/sim_bridge', '/gait_planner', '/state_publisher'} | {
        f'/leg_{leg}' for leg in ('lf', 'lm', 'lr', 'rf', 'rm', 'rr')}
    leg = params['/leg_rm']['ros__parameters']
    assert leg['leg'] == 'rm' and {k: leg[k] for k in exp.legs} == exp.legs
    assert set(exp.legs) <= {p.name for p in LEG_PARAMETERS}
    assert params['/sim_bridge']['ros__parameters']['scene'] == 'paper_blocks'
    assert params['/sim_bridge']['ros__parameters']['start_paused'] is False
