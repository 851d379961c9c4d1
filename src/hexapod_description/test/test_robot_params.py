"""robot.yaml parsing and validation."""
import copy

import pytest
import yaml

from hexapod_description.robot import default_robot_path, load_robot, parse_robot

DATA = yaml.safe_load(default_robot_path().read_text())


def test_paper_dimensions():
    r = load_robot()
    assert r.body_radius == 0.0799
    assert (r.coxa.length, r.femur.length, r.tibia.length) == (0.050, 0.072, 0.116)
    assert r.total_mass == pytest.approx(1.347, abs=1e-9)


@pytest.mark.parametrize('path,value,match', [
    (('leg', 'femur', 'length'), -0.1, 'leg.femur.length must be > 0'),
    (('leg', 'tibia', 'mass'), float('nan'), 'leg.tibia.mass must be a finite number'),
    (('servo', 'kp'), 'stiff', 'servo.kp must be a finite number'),
    (('joints', 'ctr', 'lower'), 3.0, 'joints.ctr: lower must be < upper'),
])
def test_bad_values_are_named(path, value, match):
    data = copy.deepcopy(DATA)
    d = data
    for k in path[:-1]:
        d = d[k]
    d[path[-1]] = value
    with pytest.raises(ValueError, match=match):
        parse_robot(data)


def test_missing_section_and_file():
    data = copy.deepcopy(DATA)
    del data['servo']
    with pytest.raises(ValueError, match='missing section servo'):
        parse_robot(data)
    with pytest.raises(FileNotFoundError):
        load_robot('/nonexistent/robot.yaml')
