"""Campaign runs as Ray tasks (issue 23.4): a spec run through a local Ray of two workers gives
the same measures, run for run, as through the local pool (lockstep is deterministic); an
address with no cluster is one line, no traceback."""
import csv
import subprocess
import sys
import time

import pytest
import yaml

pytestmark = pytest.mark.ros

CLI = [sys.executable, '-m', 'hexapod_cli.cli', '-q', 'campaign']
SPEC = dict(name='tiny_ray', duration=2.0, seeds=1, cases=['case1', 'case4'],
            families=['rough:difficulty=0.5'])
MEASURES = ('name', 'ok', 'fell', 'roll_rms_deg', 'pitch_rms_deg', 'height_rms_mm',
            'slippage_mm', 'early_touchdowns', 'cost_of_transport')


def _env(tmp_path):
    import os
    env = {k: v for k, v in os.environ.items() if k != 'ROS_DOMAIN_ID'}
    return dict(env, ROS_AUTOMATIC_DISCOVERY_RANGE='LOCALHOST',
                ROS_LOG_DIR=str(tmp_path / 'ros_log'), RAY_USAGE_STATS_ENABLED='0')


def _table(path):
    with open(path / 'runs.csv') as f:
        return sorted(tuple(r[k] for k in MEASURES) for r in csv.DictReader(f))


def test_a_campaign_through_ray_measures_what_the_local_pool_does(tmp_path):
    spec = tmp_path / 'tiny.yaml'
    spec.write_text(yaml.safe_dump(SPEC))
    env = _env(tmp_path)
    # the reference on the fast path (the graph's measures: tests/test_fast_run.py)
    pool = subprocess.run([*CLI, str(spec), '--out', str(tmp_path / 'pool'), '--jobs', '2',
                           '--fast'], env=env, capture_output=True, text=True, timeout=600)
    assert pool.returncode == 0, pool.stdout + pool.stderr
    ray = subprocess.run([*CLI, str(spec), '--out', str(tmp_path / 'ray'), '--jobs', '2',
                          '--ray'], env=env, capture_output=True, text=True, timeout=600)
    assert ray.returncode == 0, ray.stdout + ray.stderr
    assert 'ray: a local Ray, 2 CPUs' in ray.stdout
    assert _table(tmp_path / 'ray') == _table(tmp_path / 'pool')
    assert len(_table(tmp_path / 'ray')) == 2
    assert all((tmp_path / 'ray' / 'runs' / r[0]).is_dir() for r in _table(tmp_path / 'ray'))


def test_an_address_without_a_cluster_is_one_line(tmp_path):
    spec = tmp_path / 'tiny.yaml'
    spec.write_text(yaml.safe_dump(SPEC))
    t0 = time.monotonic()
    out = subprocess.run([*CLI, str(spec), '--out', str(tmp_path / 'x'), '--ray',
                          '127.0.0.1:9'], env=_env(tmp_path), capture_output=True, text=True,
                         timeout=120)
    assert out.returncode == 2 and time.monotonic() - t0 < 60
    assert 'no Ray cluster answers there' in out.stderr and 'Traceback' not in out.stderr
    assert len(out.stderr.strip().splitlines()) == 1, out.stderr
