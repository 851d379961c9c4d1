"""The bootstrap and the test runner fail loudly."""
import glob
import os
from pathlib import Path
import subprocess
import sys

import pytest

ROOT = Path(__file__).resolve().parents[1]


def _other_python() -> str:
    pyenv = os.path.expanduser('~/.pyenv/versions')
    for pattern in ('/usr/bin/python3', f'{pyenv}/3.1[013]*/bin/python3',
                    f'{pyenv}/3.[89]*/bin/python3'):
        for p in sorted(glob.glob(pattern)):
            out = subprocess.run([p, '-c', 'import sys; print(sys.version_info[:2] == (3, 12))'],
                                 capture_output=True, text=True)
            if out.returncode == 0 and out.stdout.strip() == 'False':
                return p
    pytest.skip('no non-3.12 Python on this machine')


def test_bootstrap_refuses_python_that_is_not_312(tmp_path):
    env = dict(os.environ, HEXAPOD_PYTHON=_other_python(), HEXAPOD_VENV=str(tmp_path / 'venv'))
    out = subprocess.run([str(ROOT / 'scripts' / 'bootstrap')], env=env, capture_output=True,
                         text=True, timeout=60)
    assert out.returncode != 0
    assert 'Python 3.12' in out.stderr
    assert not (tmp_path / 'venv').exists()


def test_bootstrap_refuses_missing_python(tmp_path):
    env = dict(os.environ, HEXAPOD_PYTHON=str(tmp_path / 'nope'),
               HEXAPOD_VENV=str(tmp_path / 'venv'))
    out = subprocess.run([str(ROOT / 'scripts' / 'bootstrap')], env=env, capture_output=True,
                         text=True, timeout=60)
    assert out.returncode != 0
    assert 'not an executable' in out.stderr


def _run_suite(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([str(ROOT / 'scripts' / 'test'), '-p', 'no:cacheprovider', *args],
                          capture_output=True, text=True, timeout=300)


def test_suite_fails_on_a_failing_test(tmp_path):
    (tmp_path / 'test_fails.py').write_text('def test_fails():\n    assert 1 == 2\n')
    out = _run_suite(str(tmp_path / 'test_fails.py'))
    assert out.returncode != 0, out.stdout
    assert '1 failed' in out.stdout


def test_suite_fails_when_nothing_is_collected(tmp_path):
    (tmp_path / 'test_empty.py').write_text('# no tests here\n')
    out = _run_suite(str(tmp_path / 'test_empty.py'))
    assert out.returncode != 0, out.stdout
    assert 'collected no tests' in out.stderr


def test_suite_passes_on_a_passing_test(tmp_path):
    (tmp_path / 'test_passes.py').write_text('def test_passes():\n    assert 1 == 1\n')
    out = _run_suite(str(tmp_path / 'test_passes.py'))
    assert out.returncode == 0, out.stdout + out.stderr
    assert sys.version_info[:2] == (3, 12)
