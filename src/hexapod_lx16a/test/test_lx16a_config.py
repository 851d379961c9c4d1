"""The LX-16A servo config (hexapod_lx16a.config): units, validation, the joints' reach."""
import math

from hexapod_description.robot import JOINT_NAMES, load_robot
from hexapod_dynamixel.units import joint_limits
from hexapod_lx16a import protocol as P
from hexapod_lx16a.config import CAPABILITIES, load_config, parse_config
import pytest
import yaml


def packaged():
    return yaml.safe_load(open(load_config().source).read())


def test_the_packaged_config_maps_every_joint_and_reaches_its_robot():
    cfg = load_config()
    assert [s.joint for s in cfg.ordered()] == list(JOINT_NAMES)
    assert len({s.servo_id for s in cfg.ordered()}) == 18
    assert cfg.capabilities == CAPABILITIES and cfg.baudrate == 115200
    cfg.check_reach(joint_limits(load_robot(cfg.robot or None)))


def test_units_are_240_degrees_over_1000_about_500():
    s = load_config().servos['lf_fti']
    assert s.to_position(s.offset) == P.CENTRE
    assert s.to_position(s.offset + math.radians(120)) == 1000
    assert s.to_angle(0) == pytest.approx(s.offset - math.radians(120))
    assert s.to_position(s.offset + 10.0) == 1000       # clipped
    for p in (0, 137, 500, 999):
        assert s.to_position(s.to_angle(p)) == p


@pytest.mark.parametrize('edit,message', [
    (lambda d: d['joints'].pop('rr_fti'), 'missing'),
    (lambda d: d['joints']['lf_tc'].update(id=2), 'twice'),
    (lambda d: d['joints']['lf_tc'].update(direction=0), 'direction'),
    (lambda d: d['joints']['lf_tc'].update(id=254), 'id'),
    (lambda d: d['capabilities'].update(effort='measured'), 'capabilities'),
    (lambda d: d['capabilities'].update(imu=True), 'capabilities'),
    (lambda d: d.update(voltage_range=[8.4, 6.0]), 'voltage_range'),
    (lambda d: d.update(servo_model='x'), 'unknown'),
])
def test_a_wrong_config_is_refused_naming_what(edit, message):
    data = packaged()
    edit(data)
    with pytest.raises(ValueError, match=message):
        parse_config(data)


def test_limits_beyond_the_servo_are_refused():
    data = packaged()
    data['joints']['lm_ctr']['offset'] = 1.2       # the joint's -100 deg out of reach
    cfg = parse_config(data)
    with pytest.raises(ValueError, match='lm_ctr'):
        cfg.check_reach(joint_limits(load_robot(cfg.robot or None)))
