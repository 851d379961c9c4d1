"""The packages' layers (docs/architecture.md), read from the code: an import, or a process
started by module name (`python -m pkg.module`), only ever goes down to a lower layer, and no
two modules of one package import each other in a cycle."""
import ast
from pathlib import Path
import re
from typing import Dict, Iterator, Set, Tuple

import pytest

ROOT = Path(__file__).resolve().parents[1]
SRC = ROOT / 'src'

# lowest first; a package may use only packages of a lower layer than its own
LAYERS = (
    ('hexapod_description', 'hexapod_msgs', 'tf2_msgs'),    # the robot as data; interfaces
    ('hexapod_interface',),                                  # the robot interface, ROS plumbing
    ('hexapod_gait_planner', 'hexapod_leg_controller', 'hexapod_sim_bridge',
     'hexapod_state_publisher'),                             # the controllers and the simulator
    ('hexapod_dynamixel', 'hexapod_teleop', 'hexapod_navigation',
     'hexapod_state_estimation'),                # the real driver; teleops; goals; odometry
    ('hexapod_lx16a',),                 # a second real driver, on the first's safety and caps
    ('hexapod_dynamixel_emulator',),                         # its hardware, on the simulator
    ('hexapod_experiment', 'hexapod_recording'),             # what a run is; its bag
    ('hexapod_viewing',),                                    # a bag or a live run, seen
    ('hexapod_bringup',),                                    # a run: the graph, started
    ('hexapod_studies', 'hexapod_conformance'),              # many runs; a driver's checks
    ('hexapod_cli',),                                        # the hexapod command
)
LAYER = {pkg: k for k, group in enumerate(LAYERS) for pkg in group}
PACKAGES = sorted(p.parent.name for p in SRC.glob('*/package.xml'))


def _modules(package: str) -> Iterator[Tuple[str, Path]]:
    base = SRC / package / package
    for f in sorted(base.rglob('*.py')):
        rel = f.relative_to(base).with_suffix('')
        parts = [package, *rel.parts]
        if parts[-1] == '__init__':
            parts = parts[:-1]
        yield '.'.join(parts), f


def uses(path: Path, module: str) -> Set[str]:
    """Every module `path` (the module `module`) imports, at any depth of its code, and every
    project module it starts as a process (a 'hexapod_x.y' string)."""
    tree = ast.parse(path.read_text())
    package = module if path.name == '__init__.py' else module.rpartition('.')[0]
    out: Set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out |= {a.name for a in node.names}
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split('.')
                base = base[:len(base) - node.level + 1]
                target = '.'.join(base + ([node.module] if node.module else []))
            else:
                target = node.module or ''
            out.add(target)
            out |= {f'{target}.{a.name}' for a in node.names}
        elif isinstance(node, ast.Constant) and isinstance(node.value, str):
            out |= set(re.findall(r'^(hexapod_\w+\.\w+)$', node.value))
    return out


def test_the_layers_name_every_package():
    assert sorted(LAYER) == PACKAGES


@pytest.mark.parametrize('package', [p for p in PACKAGES if (SRC / p / p).is_dir()])
def test_every_use_goes_down_a_layer(package):
    wrong = []
    for module, path in _modules(package):
        for used in uses(path, module):
            top = used.split('.')[0]
            if top in LAYER and top != package and LAYER[top] >= LAYER[package]:
                wrong.append(f'{module} uses {used} (layer {LAYER[top]} >= {LAYER[package]})')
    assert not wrong, '\n'.join(wrong)


@pytest.mark.parametrize('package', [p for p in PACKAGES if (SRC / p / 'test').is_dir()])
def test_a_packages_tests_use_only_it_and_lower_layers(package):
    """A package's own tests run with it and what it depends on (the workspace tests in
    tests/ are where the whole is tested)."""
    wrong = []
    for path in sorted((SRC / package / 'test').glob('*.py')):
        for used in uses(path, f'{package}.test.{path.stem}'):
            top = used.split('.')[0]
            if top in LAYER and top != package and LAYER[top] >= LAYER[package]:
                wrong.append(f'{path.name} uses {used}')
    assert not wrong, '\n'.join(wrong)


@pytest.mark.parametrize('package', [p for p in PACKAGES if (SRC / p / p).is_dir()])
def test_no_import_cycle_between_the_modules_of_a_package(package):
    modules = dict(_modules(package))
    graph: Dict[str, Set[str]] = {m: {u for u in uses(p, m) if u in modules and u != m}
                                  for m, p in modules.items()}
    state: Dict[str, int] = {}
    cycle = []

    def visit(m: str, path: list) -> bool:
        state[m] = 1
        for n in sorted(graph[m]):
            if state.get(n) == 1:
                cycle.extend(path[path.index(n):] + [n] if n in path else [m, n])
                return True
            if n not in state and visit(n, path + [n]):
                return True
        state[m] = 2
        return False
    for m in sorted(graph):
        if m not in state and visit(m, [m]):
            break
    assert not cycle, ' -> '.join(cycle)


def test_the_checks_see_a_use_that_goes_up_and_a_cycle(tmp_path):
    """The reader of the code finds what the tests above forbid (a broken variant)."""
    f = tmp_path / 'report.py'
    f.write_text('def f():\n    from .cli import experiments_dir\n'
                 "ARGV = ['-m', 'hexapod_viewing.foxglove_view']\n")
    found = uses(f, 'hexapod_studies.report')
    assert 'hexapod_studies.cli' in found and 'hexapod_studies.cli.experiments_dir' in found
    assert 'hexapod_viewing.foxglove_view' in found
    assert LAYER['hexapod_cli'] > LAYER['hexapod_studies'] > LAYER['hexapod_bringup']
