"""Two runs never share a bag (issue 13.1): the bag name is claimed by an exclusive mkdir of
its log directory, the default names are passed over once claimed, and a run refused a
taken name touches nothing of the other run's."""
import os
from pathlib import Path
import subprocess
import sys
import threading

from hexapod_recording.bag import bag_info
from hexapod_bringup.orchestrator import BagTaken, claim_bag, default_bag_path, new_directory
import pytest
import yaml

CLI = [sys.executable, '-m', 'hexapod_cli.cli', '-q']


def test_of_many_claims_of_one_name_exactly_one_wins(tmp_path):
    bag = tmp_path / 'bags' / 'run'
    wins, taken = [], []
    barrier = threading.Barrier(16)

    def claim():
        barrier.wait()
        try:
            wins.append(claim_bag(bag))
        except BagTaken:
            taken.append(1)
    threads = [threading.Thread(target=claim) for _ in range(16)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert len(wins) == 1 and len(taken) == 15 and wins[0].is_dir()
    assert default_bag_path(tmp_path / 'bags', 'run').name != 'run'


def test_the_default_name_passes_over_a_claimed_one(tmp_path):
    first = default_bag_path(tmp_path, 'case4')
    claim_bag(first)
    second = default_bag_path(tmp_path, 'case4')
    assert second != first and second.name.startswith(first.name)
    dirs = []
    barrier = threading.Barrier(8)

    def make():
        barrier.wait()
        dirs.append(new_directory(tmp_path, 'sweep_x'))
    threads = [threading.Thread(target=make) for _ in range(8)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert len(set(dirs)) == 8


@pytest.mark.ros
def test_two_runs_started_together_get_two_whole_bags(tmp_path):
    cfg = tmp_path / 'short.yaml'
    cfg.write_text(yaml.safe_dump(dict(name='short', scene='flat', duration=2.0)))
    env = {k: v for k, v in os.environ.items() if k != 'ROS_DOMAIN_ID'}
    bags = tmp_path / 'bags'
    procs = [subprocess.Popen([*CLI, '--bags-dir', str(bags), 'run', str(cfg), '--composed'],
                              env=env,
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
             for _ in range(2)]
    outs = [p.communicate(timeout=240) for p in procs]
    assert all(p.returncode == 0 for p in procs), outs
    made = sorted(p for p in bags.iterdir() if not p.name.endswith('.logs'))
    assert len(made) == 2, [p.name for p in bags.iterdir()]
    for bag in made:
        info = bag_info(bag)                       # whole: metadata and every tick
        assert info['topics']['/joint_states']['count'] >= 40
        assert not list(bag.glob('*.damaged'))
    # a third run given one of those bags is refused and leaves it as it was
    before = {p: p.stat().st_mtime_ns for p in made[0].rglob('*')}
    out = subprocess.run([*CLI, 'run', str(cfg), '--bag', str(made[0])], env=env,
                         capture_output=True, text=True, timeout=60)
    assert out.returncode == 2 and 'exists' in out.stderr
    assert {p: p.stat().st_mtime_ns for p in made[0].rglob('*')} == before
    assert Path(f'{made[0]}.logs').is_dir()
