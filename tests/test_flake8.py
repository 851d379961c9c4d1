"""Code style at ament_flake8's line length."""
from pathlib import Path
import subprocess
import sys

ROOT = Path(__file__).resolve().parents[1]


def test_flake8_clean():
    paths = [str(ROOT / p) for p in ('src', 'tests', 'scripts', 'benchmarks', 'conftest.py')]
    out = subprocess.run([sys.executable, '-m', 'flake8', *paths], capture_output=True,
                         text=True, cwd=ROOT)
    assert out.returncode == 0, out.stdout + out.stderr
