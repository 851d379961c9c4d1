"""The bring-up tools' pure parts without a bus: calibration's eqs. (1)-(2) and its copy of
the servo config, the legs-in-the-air check's holding torques and verdicts, the id lists."""
import math

from hexapod_description.robot import JOINT_NAMES, load_robot
from hexapod_dynamixel.bringup import parse_ids
from hexapod_dynamixel.calibration import calibrate, joint_calibration, range_problems
from hexapod_dynamixel.calibration import REFERENCE, write_copy
from hexapod_dynamixel.leg_check import direction_verdict, directions, holding_torques
from hexapod_dynamixel.leg_check import joints_of, judge, seen
from hexapod_dynamixel.units import joint_limits, load_servo_config
import pytest
import yaml


def _truth(name, flip=(), shift=0.0):
    """A servo config, the servos as built: some mounted the other way, horns shifted."""
    c = load_servo_config(name)
    data = yaml.safe_load(open(c.source).read())
    for j, v in data['joints'].items():
        v['direction'] = -v['direction'] if j in flip else v['direction']
        v['offset'] = v['offset'] + shift
    return c, load_servo_config(data)


def _ticks(config, angles):
    return {s.dxl_id: s.to_ticks(angles[j]) for j, s in config.servos.items()}


@pytest.mark.parametrize('name', ['phantomx', ''])
def test_calibration_recovers_directions_and_offsets(name):
    config, truth = _truth(name, flip=('lf_ctr', 'rr_fti', 'lm_tc'), shift=0.05)
    ref = {j: REFERENCE[j.rsplit('_', 1)[1]] for j in JOINT_NAMES}
    moved = {j: a + math.radians(25) for j, a in ref.items()}
    result = calibrate(config, _ticks(truth, ref), _ticks(truth, moved))
    step = 1 / truth.model.ticks_per_rad
    for j, s in truth.servos.items():
        assert result[j][0] == s.direction
        assert result[j][1] == pytest.approx(s.offset, abs=step)


def test_a_joint_that_did_not_move_is_named():
    config = load_servo_config('phantomx')
    s = config.servos['lf_fti']
    assert joint_calibration(s, 512, 512 + 100, -math.pi / 2) == (1, pytest.approx(
        -math.pi / 2))
    with pytest.raises(ValueError, match=r'lf_fti moved 2\.\d deg'):
        joint_calibration(s, 512, 520, -math.pi / 2)
    ticks = {i: 512 for i in range(1, 19)}
    with pytest.raises(ValueError) as e:
        calibrate(config, ticks, {**ticks, 2: 300})
    assert 'lf_ctr' in str(e.value) and 'lf_tc' not in str(e.value)   # id 2 moved


def test_the_copy_is_new_loaded_back_and_never_the_source(tmp_path):
    config, truth = _truth('phantomx', flip=('rf_ctr',))
    ref = {j: REFERENCE[j.rsplit('_', 1)[1]] for j in JOINT_NAMES}
    moved = {j: a + math.radians(20) for j, a in ref.items()}
    result = calibrate(config, _ticks(truth, ref), _ticks(truth, moved))
    out = tmp_path / 'mine.yaml'
    back = write_copy(config, result, out)
    assert config.servos['rf_ctr'].direction == 1 and back.servos['rf_ctr'].direction == -1
    assert all(back.servos[j].direction == 1 for j in JOINT_NAMES if j != 'rf_ctr')
    assert back.model.name == 'ax12a' and back.robot == 'phantomx'
    assert out.read_text().startswith('# ') and len(back.servos) == 18
    before = out.read_text()
    with pytest.raises(FileExistsError):
        write_copy(config, result, out)
    assert out.read_text() == before
    with pytest.raises(FileExistsError):
        write_copy(config, result, config.source)     # the shipped file
    assert range_problems(back, joint_limits(load_robot('phantomx'))) == []


def test_an_offset_the_servo_cannot_span_is_named():
    _, shifted = _truth('phantomx', shift=2.0)        # horns 115 deg off: beyond 300 deg
    problems = range_problems(shifted, joint_limits(load_robot('phantomx')))
    assert problems and all("beyond the servo's 0-1023" in p for p in problems)


def test_holding_torques_of_a_leg_in_the_air():
    robot = load_robot('phantomx')
    g, f, t = 9.81, robot.femur, robot.tibia
    at = holding_torques(robot, 0.0, -math.pi / 2)       # femur horizontal, tibia down
    assert at['tc'] == 0.0 and at['fti'] == pytest.approx(0.0, abs=1e-12)
    assert at['ctr'] == pytest.approx(g * (f.mass * f.length / 2 + t.mass * f.length))
    lifted = holding_torques(robot, 0.35, -math.pi / 2)
    assert lifted['fti'] == pytest.approx(g * t.mass * t.length / 2 * math.sin(0.35))


def test_the_direction_comes_from_the_held_load():
    assert direction_verdict(0.05, 0.048, 0.0015) == 'ok'
    assert direction_verdict(-0.035, 0.048, 0.0015) == 'reversed'
    assert direction_verdict(0.0, 0.0, 0.0015) == 'not observable'
    assert direction_verdict(0.0005, 0.048, 0.0015) == 'unclear'
    config = load_servo_config('phantomx')
    robot = load_robot('phantomx')
    held = {j: (0.35 if j.endswith('ctr') else -math.pi / 2 if j.endswith('fti') else 0.0,
                0.0) for j in JOINT_NAMES}
    tau = holding_torques(robot, 0.35, -math.pi / 2)
    held.update(lf_ctr=(0.35, -tau['ctr']), lf_fti=(-math.pi / 2, -tau['fti']),
                rf_ctr=(0.35, tau['ctr']), rf_fti=(-math.pi / 2, tau['fti']))
    got = directions(config, robot, held)
    # lf's femur is really down (reversed CTr): its tibia then leans in, its load is right
    assert got['lf_ctr'][1] == 'reversed' and got['lf_fti'][1] == 'ok'
    assert got['rf_ctr'][1] == 'ok' and got['rf_fti'][1] == 'ok'
    assert got['lf_tc'][1] == 'not observable'


def test_what_a_joint_check_names():
    amp, tol = math.radians(5), math.radians(2)
    assert judge('x', amp, tol, (amp, -amp), 0.001, 'ok') == []
    assert 'hardly moves' in judge('x', amp, tol, (0.001, -amp), 0.0, 'ok')[0]
    assert judge('x', amp, tol, (-amp, amp), 0.0, 'ok') == ['moves opposite to its goal']
    assert 'tracking error 3.0 deg' in judge('x', amp, tol, (amp, -amp), math.radians(3),
                                             'ok')[0]
    assert judge('x', amp, tol, (amp, -amp), 0.0, 'reversed')[0].startswith('reversed')
    assert judge('x', amp, tol, (amp, -amp), 0.0, 'reversed (seen)') == [
        "reversed: seen turning opposite to the config's direction"]


def test_ids_and_joints_lists():
    assert parse_ids('1-3,7, 5') == [1, 2, 3, 5, 7]
    for bad in ('', '3-1', 'x', '250-260'):
        with pytest.raises(ValueError, match='ids'):
            parse_ids(bad)
    config = load_servo_config('phantomx')
    assert joints_of('lf_ctr, rr_fti', config) == ['lf_ctr', 'rr_fti']
    assert len(joints_of(None, config)) == 18
    with pytest.raises(ValueError, match='lf_knee'):
        joints_of('lf_knee', config)


def test_the_users_eyes_decide_only_where_the_load_cannot():
    asked = []

    def ask(joint, way):
        asked.append((joint, way))
        return joint != 'lf_tc'
    hook, answer = seen('lf_tc', ask, 'not observable')
    hook()
    assert answer == ['reversed (seen)'] and asked[0][1].startswith('counterclockwise')
    hook, answer = seen('rf_tc', ask, 'not observable')
    hook()
    assert answer == ['ok (seen)']
    hook, answer = seen('lf_ctr', ask, 'ok')        # the load told: nobody is asked
    hook()
    assert answer == [] and len(asked) == 2
    hook, answer = seen('lf_tc', None, 'not observable')     # without --ask
    hook()
    assert answer == []
