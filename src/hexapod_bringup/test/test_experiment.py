"""Experiment configs (no ROS)."""
from hexapod_bringup.experiment import ConfigError, load_experiment, parse_experiment
from hexapod_bringup.graph import graph_commands, graph_parameters
import pytest

from hexapod_bringup.cli import experiments_dir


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
                                legs=dict(omega_n=240.0), gait=dict(gait='wave')))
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
    (dict(name='x', driver='dynamixel'), 'driver'),
    ([1, 2], 'mapping'),
])
def test_bad_configs(data, key):
    with pytest.raises(ConfigError, match=key):
        parse_experiment(data)
