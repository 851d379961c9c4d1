"""A less ideal robot closed loop (issue 24): the bridge applies the experiment's `realism:`
section, a randomised world included; a run repeated is bit-identical (the noise and the world
are drawn from the run's seed), another seed gives another run, and the bag's config records
the world it ran, which loads again to the same world."""

from hexapod_experiment.experiment import load_experiment, parse_experiment
from hexapod_experiment.experiment import resolve_experiment
from hexapod_recording.bag import bag_info, read_messages
import experiment_runs
import pytest
import yaml

pytestmark = pytest.mark.ros

WRENCH = '/feet/lf/wrench'
REALISM = dict(
    servo='xm430_w350', force_noise_n=0.3, force_bias_n=0.1, gyro_noise=0.01, gyro_bias=0.01,
    sensor_latency_ms=10.0, command_latency_ms=[0.0, 20.0], ground_friction=[0.6, 1.0],
    payload_kg=0.3, leg_failure='limp', failed_leg='rm', failure_time=3.0,
    push_time=2.0, push_force_n=20.0, push_duration=0.1, push_direction_deg=90.0)


def _run(tmp_path, ros_env, name, seed):
    cfg = load_experiment(resolve_experiment('case4')).to_dict()
    cfg.update(name=name, scene='flat', duration=4.0, seed=seed, realism=REALISM)
    bag, out = experiment_runs.run(tmp_path, ros_env, cfg)
    topics = {t: [(m.log_time, m.data) for m in read_messages(bag, [t])]
              for t in (WRENCH, '/joint_states', '/imu', '/body/pose')}
    return topics, yaml.safe_load(bag_info(bag)['custom_data']['config'])


def test_a_less_ideal_run_repeats_bit_for_bit_and_records_its_world(tmp_path, ros_env):
    a, config = _run(tmp_path, ros_env, 'a', 3)
    b, _ = _run(tmp_path, ros_env, 'b', 3)
    c, other = _run(tmp_path, ros_env, 'c', 4)
    for topic in a:
        assert a[topic] == b[topic], topic
    assert a[WRENCH] != c[WRENCH] and a['/body/pose'] != c['/body/pose']
    assert len(a[WRENCH]) == 81
    world = config['realism_world']
    assert set(world) == {'command_latency_ms', 'ground_friction'}
    assert world != other['realism_world']
    assert parse_experiment(config).realism_values() == {
        **{k: v for k, v in REALISM.items() if not isinstance(v, list)}, **world}
