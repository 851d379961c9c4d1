"""A less ideal robot closed loop (issue 24, sensor realism and pushes): the bridge applies
the experiment's `realism:` section; a noisy run repeated is bit-identical (the noise is
seeded by the run's seed), another seed gives other noise, and the noise is in the bag."""

from hexapod_experiment.experiment import load_experiment, resolve_experiment
from hexapod_recording.bag import read_messages
import experiment_runs
import pytest

pytestmark = pytest.mark.ros

WRENCH = '/feet/lf/wrench'


def _run(tmp_path, ros_env, name, seed):
    cfg = load_experiment(resolve_experiment('case4')).to_dict()
    cfg.update(name=name, scene='flat', duration=4.0, seed=seed, realism=dict(
        force_noise_n=0.3, force_bias_n=0.1, gyro_noise=0.01, encoder_resolution=0.0015,
        push_time=2.0, push_force_n=20.0, push_duration=0.1, push_direction_deg=90.0))
    bag, _ = experiment_runs.run(tmp_path, ros_env, cfg)
    return {t: [(m.log_time, m.data) for m in read_messages(bag, [t])]
            for t in (WRENCH, '/joint_states', '/imu', '/body/pose')}


def test_a_noisy_run_repeats_bit_for_bit_and_another_seed_differs(tmp_path, ros_env):
    a = _run(tmp_path, ros_env, 'a', 3)
    b = _run(tmp_path, ros_env, 'b', 3)
    c = _run(tmp_path, ros_env, 'c', 4)
    for topic in a:
        assert a[topic] == b[topic], topic
    assert a[WRENCH] != c[WRENCH]
    assert len(a[WRENCH]) == 81
