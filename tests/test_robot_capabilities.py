"""A robot that says what it has: an experiment that needs what its robot lacks is refused
at load, naming what is missing (hexapod_dynamixel.capabilities, experiment.py)."""
from pathlib import Path

from hexapod_experiment.experiment import ConfigError, parse_experiment
import pytest
import yaml


def _exp(**extra):
    data = dict(name='x', driver='dynamixel', mode='realtime', scene='flat',
                dynamixel=dict(emulate=True, servo_config='phantomx'))
    data.update(extra)
    return parse_experiment(data)


def test_the_reflexes_on_a_robot_without_foot_force_are_refused(tmp_path):
    with pytest.raises(ConfigError, match=r'lacks foot_force \(legs.adaptive'):
        _exp(legs=dict(adaptive=True))          # the stock PhantomX: none
    from hexapod_dynamixel.units import servo_config_path
    data = yaml.safe_load(Path(servo_config_path('phantomx')).read_text())
    data['capabilities']['foot_force'] = 'estimated'    # its driver estimates them
    path = tmp_path / 'estimated.yaml'
    path.write_text(yaml.safe_dump(data))
    _exp(legs=dict(adaptive=True), dynamixel=dict(emulate=True, servo_config=str(path)))


def test_levelling_without_an_imu_is_refused():
    with pytest.raises(ConfigError, match=r'lacks imu \(posture'):
        _exp(legs=dict(adaptive=False), posture=dict(posture_control=True))


def test_what_the_robot_has_is_accepted():
    exp = _exp(legs=dict(adaptive=False))       # case 1: no reflexes, no IMU
    assert exp.dynamixel['servo_config'] == 'phantomx'
    # the sensor-board robot has both
    parse_experiment(dict(name='y', driver='dynamixel', mode='realtime', scene='flat',
                          dynamixel=dict(emulate=True), posture=dict(posture_control=True)))


def test_an_unknown_servo_config_names_the_key():
    with pytest.raises(ConfigError, match='dynamixel.servo_config'):
        _exp(dynamixel=dict(emulate=True, servo_config='nosuchrobot'))


def test_a_servo_config_chooses_the_robot_of_every_node():
    """One line (dynamixel.servo_config: phantomx) and every node models the PhantomX; the
    emulator plays it; the packaged servo config leaves the packaged robot."""
    from hexapod_bringup.graph import emulator_command, graph_parameters
    from hexapod_experiment.experiment import load_experiment, parse_experiment
    from hexapod_experiment.experiment import resolve_experiment
    d = load_experiment(resolve_experiment('dynamixel_emulated')).to_dict()
    plain = graph_parameters(parse_experiment(d))
    assert all('robot_file' not in params for _, params in plain.values())
    d['dynamixel'] = dict(d['dynamixel'], servo_config='phantomx')
    d['legs'] = dict(d['legs'], adaptive=False)     # case 1 on the PhantomX
    exp = parse_experiment(d)
    nodes = graph_parameters(exp)
    models = {name for name, (_, params) in nodes.items()
              if params.get('robot_file') == 'phantomx'}
    assert models == set(nodes) - {'driver'}, models
    exp.dynamixel.update(port='/tmp/servos', sensor_port='/tmp/board')   # as a run links them
    argv = emulator_command(exp)
    assert argv[argv.index('--servo-config') + 1] == 'phantomx'
