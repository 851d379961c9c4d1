"""hexapod tune closed loop (issue 23.2): a tiny study through the CLI, real runs on real
nodes; its trials' bags hold only what the measures read, its best is a ready experiment, its
report compares it with the base case on held-out seeds; run again, it runs nothing more."""
import subprocess
import sys

from hexapod_experiment.experiment import load_experiment
import pytest
import yaml

pytestmark = pytest.mark.ros

CLI = [sys.executable, '-m', 'hexapod_cli.cli', '-q', 'tune']


def test_a_tiny_study_tunes_validates_and_resumes(tmp_path, ros_env):
    from hexapod_recording.bag import bag_info
    from hexapod_studies.report import MEASURED_TOPICS
    spec = tmp_path / 'tiny.yaml'
    spec.write_text(yaml.safe_dump(dict(
        name='tiny', base='case4', family='flat', duration=1.5, training_seeds=[0],
        held_out_seeds=[1], trials=2, objective={'roll_rms_deg': 1.0},
        parameters={'legs.zeta': {'low': 0.5, 'high': 1.2}})))
    out = tmp_path / 'study'
    done = subprocess.run([*CLI, str(spec), '--out', str(out), '--jobs', '1'], env=ros_env,
                          capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stdout + done.stderr
    assert 'trial 1:' in done.stdout and 'validation' in done.stdout
    topics = set(bag_info(out / 'trials' / 'trial_0000' / 's0')['topics'])
    assert topics <= set(MEASURED_TOPICS) | {'/robot_description', '/tf_static'}
    best = load_experiment(out / 'best.yaml')
    assert 0.5 <= best.legs['zeta'] <= 1.2
    report = (out / 'report.md').read_text()
    assert '## Held out: best against case4 on seeds [1]' in report
    again = subprocess.run([*CLI, str(spec), '--out', str(out), '--jobs', '1'], env=ros_env,
                           capture_output=True, text=True, timeout=600)
    assert again.returncode == 0, again.stdout + again.stderr
    assert '2 of 2 trials done' in again.stdout and 'trial ' not in again.stdout.replace(
        'best trial', '')
