"""Experiment configs (no ROS)."""
import re

from hexapod_experiment.experiment import ConfigError, load_experiment, parse_experiment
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


# Values that make no physical sense for each numeric key, chosen here from what the key means
# (not from its declared bounds): a bound that let one of them through would be a bug the
# test above cannot see. A new numeric key needs its line.
NONSENSE = {
    'gait.swing_period': [0.0, -1.0], 'gait.stance_period': [-1.0],
    'gait.step_height': [-0.01, 1.0],           # a metre-high step from a 0.12 m tall robot
    'gait.stroke': [-0.015, 1.0], 'gait.start_time': [-1.0],
    'legs.omega_n': [0.0, -300.0], 'legs.zeta': [-0.1],
    'legs.virtual_mass': [0.0, -0.4491], 'legs.force_threshold': [0.0, -1.0],
    'legs.hysteresis': [-0.5], 'legs.min_swing_progress': [1.0, -0.1],
    'legs.ground_search_depth': [-0.01, 1.0], 'legs.ground_search_speed': [0.0, -0.05],
    'legs.elevator_height': [-0.01, 0.5], 'legs.elevator_force': [0.0, -1.0],
    'legs.input_timeout': [0.0, -1.0],
    'posture.height_gain': [-1.0, 100.0], 'posture.level_gain': [-1.0, 100.0],
    'posture.max_height_rate': [0.0, 5.0],      # the torso thrown up at 5 m/s
    'posture.max_tilt_rate': [0.0, 50.0], 'posture.max_tilt': [-0.1, 2.0],
    'posture.min_plane_area': [0.0, 1.0],       # a square metre of feet on a 0.4 m robot
    'posture.plane_load': [-1.0, 1000.0],
    'posture.height_offset': [-0.05, 0.05],     # beyond the pose bounds (+-0.03 m)
    'posture.relief_memory': [0.0, 1e4], 'posture.relief_deadband': [-0.01, 1.0],
    'posture.step_height_gain': [-1.0, 10.0], 'posture.max_step_rise': [-0.01, 0.5],
    'posture.body_rise_gain': [-1.0, 10.0], 'posture.max_body_rise': [-0.01, 0.05],
    'guard.guard_max_tilt': [0.0, 3.0], 'guard.guard_max_tilt_rate': [0.0, 1000.0],
    'realism.force_noise_n': [-0.1, 1000.0], 'realism.force_bias_n': [-0.1, 1000.0],
    'realism.gyro_noise': [-0.01, 100.0], 'realism.accel_noise': [-0.1, 1000.0],
    'realism.encoder_resolution': [-0.001, 1.0],      # a radian per count is no encoder
    'realism.push_time': [-1.0], 'realism.push_force_n': [-1.0, 1e4],
    'realism.push_duration': [-0.1, 1000.0], 'realism.push_direction_deg': [1000.0],
    'realism.gyro_bias': [-0.01, 100.0], 'realism.accel_bias': [-0.1, 1000.0],
    'realism.sensor_latency_ms': [-1.0, 1e4],  # ten seconds late is no robot's bus
    'realism.command_latency_ms': [-1.0, 1e4],
    'realism.payload_kg': [-1.0, 1000.0],       # a tonne on a 1.3 kg robot
    'realism.mass_scale': [0.0, -1.0, 100.0], 'realism.ground_friction': [-0.1, 100.0],
    'realism.failure_time': [-1.0],
    'estimator.force_threshold': [0.0, -1.0], 'estimator.hysteresis': [-0.5],
    'estimator.slip_tolerance': [0.0, 2.0],     # a foot sliding 2 m a tick is not standing
    'estimator.tilt_gain': [-1.0, 1000.0], 'estimator.leg_rate_gain': [-0.1, 1.5],
    'estimator.bias_gain': [-1.0, 1000.0], 'estimator.still_bias_gain': [-1.0, 1000.0],
    'estimator.bias_prior': [-0.1, 100.0], 'estimator.leg_rate_noise': [0.0, 100.0],
    'estimator.accel_gate': [-1.0, 1000.0], 'estimator.accel_std': [0.0, 1e6],
    'estimator.leg_velocity_std': [0.0, 100.0], 'estimator.innovation_gate': [0.0, 1e12],
    'estimator.tilt_std': [0.0, 10.0], 'estimator.yaw_drift': [-0.1, 10.0],
    'estimator.gyro_std': [0.0, 100.0], 'estimator.bias_gate': [0.0, 100.0],
    'bridge.lockstep_timeout': [0.0, -1.0],
    'bridge.command_timeout': [0.0, 60.0],      # a watchdog of a minute is no watchdog
    'bridge.stats_period': [0.0, -1.0],
    'duration': [0.0, -30.0, 1e7],              # over a day of sim time
    'control_rate': [0.0, -20.0, 1e5], 'physics_dt': [0.0, -0.001, 0.1],
}


def test_every_numeric_key_has_its_nonsense_values():
    numeric = {f'{s}.{p.name}' if s else p.name for s, p in _every_key()
               if isinstance(p.default, (int, float)) and not isinstance(p.default, bool)}
    assert numeric == set(NONSENSE)


@pytest.mark.parametrize('key', sorted(NONSENSE))
def test_a_nonsense_value_is_refused_naming_its_key(key):
    section, _, name = key.rpartition('.')
    for value in NONSENSE[key]:
        data = dict(name='x', **({section: {name: value}} if section else {name: value}))
        with pytest.raises(ConfigError, match=f'^{re.escape(key)}: '):
            parse_experiment(data)


@pytest.mark.parametrize('scene,words', [
    ('stairs:rise=-1', 'rise'), ('blocks:count=100000', 'count'),
    ('rough:cell=0.0001', 'cells'), ('slope:angle_deg=90', 'angle_deg'),
    ('stairs:steps=2.5', 'steps must be an integer'),
])
def test_a_scene_the_bridge_could_not_build_is_refused_at_load(scene, words):
    with pytest.raises(ConfigError, match=f'^scene: .*{re.escape(words)}'):
        parse_experiment(dict(name='x', scene=scene))


def test_an_mjcf_scene_that_is_not_one_is_refused_at_load(tmp_path):
    garbage = tmp_path / 'garbage.xml'
    garbage.write_bytes(b'\x00\x01 not xml')
    other = tmp_path / 'other.xml'
    other.write_text('<robot name="r"/>')
    good = tmp_path / 'good.xml'
    good.write_text('<mujoco model="m"><worldbody/></mujoco>')
    with pytest.raises(ConfigError, match='^scene: .*not an MJCF file'):
        parse_experiment(dict(name='x', scene=str(garbage)))
    with pytest.raises(ConfigError, match='^scene: .*<robot>'):
        parse_experiment(dict(name='x', scene=str(other)))
    assert parse_experiment(dict(name='x', scene=str(good))).scene == str(good)


@pytest.mark.parametrize('name', ['../../../escaped', 'a' * 300, 'bad\x00name', '', '.hidden',
                                  'a/b', 'sp ace'])
def test_a_name_that_is_not_a_directory_name_is_refused(name):
    with pytest.raises(ConfigError, match='^name: '):
        parse_experiment(dict(name=name))


def test_seeds_are_exact_and_bounded():
    big = 2**53 + 1
    exp = parse_experiment(dict(name='x', scene='rough', seed=big))
    assert exp.scene_spec().endswith(f'seed={big}')
    from hexapod_description.scenes import parse_scene_spec
    assert parse_scene_spec(exp.scene_spec())[1]['seed'] == big        # not rounded
    for bad in (-1, 2**64):
        with pytest.raises(ConfigError, match='^seed: '):
            parse_experiment(dict(name='x', seed=bad))


def test_a_key_given_twice_and_a_binary_file_are_refused_naming_the_file(tmp_path):
    twice = tmp_path / 'twice.yaml'
    twice.write_text('name: x\nlegs: {omega_n: 300.0}\nlegs: {omega_n: 800.0}\n')
    with pytest.raises(ConfigError, match=f'{re.escape(str(twice))}.*given twice'):
        load_experiment(twice)
    binary = tmp_path / 'binary.yaml'
    binary.write_bytes(bytes(range(256)))
    with pytest.raises(ConfigError, match=f'{re.escape(str(binary))}: not a text file'):
        load_experiment(binary)


@pytest.mark.parametrize('topics,words', [
    (['/bogus_topic'], '/bogus_topic not a topic'), ([], 'empty'),
    (['/clock', '/clock'], 'twice'),
])
def test_record_topics_are_the_graphs(topics, words):
    with pytest.raises(ConfigError, match=f'^record.topics: .*{re.escape(words)}'):
        parse_experiment(dict(name='x', record=dict(topics=topics)))
    exp = parse_experiment(dict(name='x', record=dict(topics=['/joint_states', '/clock',
                                                              '/body/pose'])))
    assert exp.record_topics == ['/joint_states', '/clock', '/body/pose']


def test_start_pose_is_checked_and_lying_is_for_the_simulator():
    assert parse_experiment(dict(name='x', start_pose='lying')).start_pose == 'lying'
    assert 'start_pose' not in parse_experiment(dict(name='x')).to_dict()
    with pytest.raises(ConfigError, match='^start_pose: must be one of standing, lying'):
        parse_experiment(dict(name='x', start_pose='sitting'))
    with pytest.raises(ConfigError, match='^start_pose: lying is for the sim driver'):
        parse_experiment(dict(name='x', start_pose='lying', driver='dynamixel',
                              mode='realtime', dynamixel=dict(emulate=True)))


def test_a_push_after_the_run_or_realism_on_a_robot_is_refused():
    with pytest.raises(ConfigError, match='^realism: push_time: the push .* ends after'):
        parse_experiment(dict(name='x', duration=10.0, realism=dict(
            push_time=9.95, push_force_n=5.0, push_duration=0.1)))
    with pytest.raises(ConfigError, match='^realism: the simulator applies it'):
        parse_experiment(dict(name='x', driver='dynamixel', mode='realtime',
                              dynamixel=dict(emulate=True), realism=dict(force_noise_n=0.1)))
    ok = parse_experiment(dict(name='x', realism=dict(force_noise_n=0.1)))
    assert ok.to_dict()['realism'] == {'force_noise_n': 0.1}


@pytest.mark.parametrize('realism,words', [
    (dict(sensor_latency_ms=2.5), 'realism: sensor_latency_ms: 2.5 ms is not a whole'),
    (dict(command_latency_ms=[1.2, 1.8]), 'realism: command_latency_ms: .* holds no whole'),
    (dict(payload_kg=5.5), 'realism: payload_kg: 5.5 kg is more than the legs can hold'),
    (dict(payload_kg=[0.0, 4.0], mass_scale=[1.0, 4.0]), 'realism: payload_kg'),
    (dict(leg_failure='limp', failure_time=30.0), 'realism: failure_time: 30 s is not'),
    (dict(leg_failure='sulking'), 'realism.leg_failure: must be one of none, limp, locked'),
    (dict(failed_leg='lx'), 'realism.failed_leg: must be one of'),
    (dict(servo='mx64'), 'realism.servo: must be one of ideal'),
    (dict(push_force_n=20.0, push_duration=0.1, push_time=[5.0, 29.95]),
     'realism: push_time: the push .* ends after the run'),
    (dict(force_noise_n=[0.4, 0.1]), 'realism.force_noise_n: the range .* is inverted'),
    (dict(ground_friction=[0.5, 0.5]), 'realism.ground_friction: the range .* is empty')])
def test_a_realism_that_cannot_be_is_refused_at_load_naming_the_key(realism, words):
    with pytest.raises(ConfigError, match=words):
        parse_experiment(dict(name='x', duration=30.0, realism=realism))


def test_a_randomised_world_is_drawn_per_seed_and_recorded_in_the_config():
    data = dict(name='x', seed=4, realism=dict(force_noise_n=[0.1, 0.5], servo='ax12a',
                                               sensor_latency_ms=[0.0, 20.0]))
    exp = parse_experiment(data)
    world = exp.realism_values()
    assert world['servo'] == 'ax12a' and 0.1 <= world['force_noise_n'] <= 0.5
    record = exp.to_dict()
    assert record['realism'] == data['realism']
    drawn = ('force_noise_n', 'sensor_latency_ms')
    assert record['realism_world'] == {k: world[k] for k in drawn}
    again = parse_experiment(record)          # the bag's config runs the same world
    assert again.realism_values() == world
    other = parse_experiment({**data, 'seed': 5}).realism_values()
    assert other['force_noise_n'] != world['force_noise_n']
    with pytest.raises(ConfigError, match='^realism_world: .* is not the world seed 5'):
        parse_experiment({**record, 'seed': 5})


@pytest.mark.parametrize('text', ['1.0e300', '1e3', '2E-1', '-1.5e+2'])
def test_a_float_with_an_exponent_is_a_number(tmp_path, text):
    """YAML 1.1 (PyYAML) reads 1.0e300 and 1e3 as strings; the configs read them as YAML 1.2
    does: numbers, then checked for their range by name."""
    from hexapod_experiment.experiment import load_config, UniqueKeyLoader
    import yaml
    assert yaml.load(f'x: {text}', UniqueKeyLoader) == {'x': float(text)}
    assert yaml.load('x: 12', UniqueKeyLoader) == {'x': 12}        # an integer stays one
    path = tmp_path / 'x.yaml'
    path.write_text('name: x\nrealism: {push_force_n: 1.0e300}\n')
    with pytest.raises(ConfigError, match=r'realism.push_force_n: must be in \[0, 500\], '
                       r'got 1e\+300$'):
        load_config(path, parse_experiment)


@pytest.mark.parametrize('realism,words', [
    (dict(mass_scale=5.0), r'^realism: mass_scale: 5 makes the robot heavier'),
    (dict(mass_scale=[1.0, 5.0]), r'^realism: mass_scale: 5 makes the robot heavier'),
    (dict(push_force_n=20.0, push_time=1.0, push_duration=0.0),
     r'^realism: push_duration: a push of 20 N for 0 s'),
    (dict(push_force_n=20.0, push_time=1.0, push_duration=[0.0, 0.5]),
     r'^realism: push_duration: a push of 20 N for 0 s'),
])
def test_a_realism_that_cannot_be_is_refused_naming_its_key(realism, words):
    with pytest.raises(ConfigError, match=words):
        parse_experiment(dict(name='x', scene='flat', duration=5.0, realism=realism))


def test_the_start_pose_is_the_experiments_not_the_bridges():
    """bridge.start_pose would lay the simulated robot down under a planner that never stands
    it up (no /stand_up): refused, naming where it belongs."""
    with pytest.raises(ConfigError, match='bridge.start_pose: unknown parameter'):
        parse_experiment(dict(name='x', bridge=dict(start_pose='lying')))
    assert parse_experiment(dict(name='x', start_pose='lying')).start_pose == 'lying'


def test_a_route_is_kept_and_recorded_in_the_config():
    exp = parse_experiment(dict(name='x', route=[[0.5, 0], [0.5, 0.5, 1.5], [0, 0]]))
    assert exp.route == [[0.5, 0.0], [0.5, 0.5, 1.5], [0.0, 0.0]]
    assert parse_experiment(exp.to_dict()).route == exp.route
    assert 'route' not in parse_experiment(dict(name='x')).to_dict()


@pytest.mark.parametrize('route,key,words', [
    ([], 'route', 'non-empty'),
    ([[0.5, 0.0], [0.5]], 'route[1]', '[x, y] or [x, y, yaw]'),
    ([[0.5, '0']], 'route[0]', 'finite numbers'),
    ([[0.5, 0.0], [6.0, 0.0]], 'route[1]', 'beyond max_goal_distance 5 m'),
])
def test_a_bad_route_is_refused_at_load_naming_the_waypoint(route, key, words):
    with pytest.raises(ConfigError, match=f'^{re.escape(key)}: .*{re.escape(words)}'):
        parse_experiment(dict(name='x', route=route))
