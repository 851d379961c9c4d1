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


def _clean_env(tmp_path, venv):
    """What a new user's shell has: a new home, the system's PATH, nothing else."""
    (tmp_path / 'home').mkdir(exist_ok=True)
    return {'HOME': str(tmp_path / 'home'), 'PATH': '/usr/local/bin:/usr/bin:/bin',
            'HEXAPOD_VENV': str(venv)}


def _find_python(tmp_path, venv) -> subprocess.CompletedProcess:
    """The bootstrap's find_python alone (its functions, read out of the script), in a clean
    environment."""
    script = ('set -euo pipefail; eval "$(sed -n \'/^is_py312()/,/^  >\\/dev\\/null/p;'
              '/^PY312_HINT=/,/^$/p;/^candidates()/,/^}/p;/^find_python()/,/^}/p;/^die()/p;'
              f'/^log()/p\' {ROOT}/scripts/bootstrap)"; VENV={venv}; find_python')
    return subprocess.run(['bash', '-c', script], env=_clean_env(tmp_path, venv),
                          capture_output=True, text=True, timeout=120)


def test_once_the_venv_exists_no_python_needs_to_be_found(tmp_path):
    """A clean environment (env -i, another home, no pyenv on PATH) after the bootstrap made
    the venv: it is used, nothing is looked for."""
    venv = ROOT / '.venv'
    if not (venv / 'bin' / 'python').exists():
        pytest.skip('the workspace venv is not there')
    out = _find_python(tmp_path, venv)
    assert out.returncode == 0 and out.stdout.strip() == str(venv / 'bin' / 'python'), \
        out.stdout + out.stderr


def test_python_312_is_found_where_it_is_commonly_installed(tmp_path):
    """No venv yet, no 3.12 on PATH: a pyenv root of another home (root's, here) is found;
    without any, the hint names what to do on Debian 12 as well as Ubuntu 24.04."""
    out = _find_python(tmp_path, tmp_path / 'venv')
    found = glob.glob('/root/.pyenv/versions/3.12*/bin/python3.12') + glob.glob(
        '/home/*/.pyenv/versions/3.12*/bin/python3.12') + glob.glob('/usr/local/bin/python3.12')
    if found:
        assert out.returncode == 0 and out.stdout.strip(), out.stderr
        check = subprocess.run([out.stdout.strip(), '-c', 'import sys; print(sys.version_info'
                                '[:2])'], capture_output=True, text=True)
        assert check.stdout.strip() == '(3, 12)'
    else:
        assert out.returncode != 0 and 'Debian 12' in out.stderr and 'uv' in out.stderr
