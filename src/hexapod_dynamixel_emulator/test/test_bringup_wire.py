"""The bring-up scan and calibration (hexapod_dynamixel's bringup.py, calibration.py) through
the vendor's SDK against the emulator's servos, each bring-up fault injected, both protocols,
in-process (wire_rig.py: no serial port, no MuJoCo; the test's hand moves the joints)."""
import math

from hexapod_description.robot import JOINT_NAMES
from hexapod_dynamixel.bringup import Joints, read_ticks, scan, scan_summary, scan_table
from hexapod_dynamixel.calibration import guided, PROMPT_REFERENCE, REFERENCE, write_copy
from hexapod_dynamixel.faults import HealthLimits
from hexapod_dynamixel.units import load_servo_config
from hexapod_dynamixel_emulator.emulator import _parser
import pytest
from wire_rig import emulator_args, rig


def _scan(name, ids=range(0, 22), config=None, **faults):
    cfg, sim, emu, bus, servos = rig(name, **faults)
    emu.apply()         # the faults of time 0 (overheating drops the torque)
    config = config or cfg
    rows = scan(bus, config, ids, HealthLimits.of(config.model))
    summary, clean = scan_summary(rows, config)
    return {r.dxl_id: r for r in rows}, summary, clean, scan_table(rows)


@pytest.mark.parametrize('name', ['phantomx', ''])
def test_a_healthy_bus_scans_clean(name):
    rows, summary, clean, table = _scan(name)
    assert clean and len(rows) == 18, table
    assert summary.startswith('18 of 18 servos of the config answer')
    assert all(r.firmware == 45 and r.voltage == 12.0 and r.temperature == 35
               for r in rows.values())


@pytest.mark.parametrize('name', ['phantomx', ''])
def test_each_fault_is_named(name):
    config = load_servo_config(name)
    ids = {j: config.servos[j].dxl_id for j in ('lf_tc', 'lf_ctr', 'rr_fti')}
    rows, summary, clean, table = _scan(
        name, missing_id=[ids['lf_tc']], wrong_model=[(ids['rr_fti'], 18 if name else 12)],
        temperature=[(ids['lf_ctr'], 85.0)])
    assert not clean
    assert rows[ids['lf_tc']].problems == ['missing: does not answer'], table
    wrong = rows[ids['rr_fti']].problems[0]
    assert wrong.startswith('wrong model: ax') and config.model.name in wrong
    hot = rows[ids['lf_ctr']]
    assert hot.temperature == 85 and hot.errors == 'overheating'      # the servo's alarm
    assert any(p.startswith('overheating: 85 C >=') for p in hot.problems)
    others = set(rows) - set(ids.values())
    assert all(not rows[i].problems for i in others), table


@pytest.mark.parametrize('name, volts, limit', [('phantomx', 8.5, '9'), ('', 9.8, '10')])
def test_a_voltage_drop_is_named_with_its_limit(name, volts, limit):
    rows, _, clean, table = _scan(name, voltage=volts)
    assert not clean
    assert all(f'under-voltage: {volts} V < {limit} V' in r.problems for r in rows.values())


def test_an_id_not_in_the_config_is_unexpected_and_the_configs_missing():
    shipped = load_servo_config('phantomx')
    data = {'protocol': 1.0, 'model': 'ax12a', 'stall_torque': 1.5, 'joints': {
        s.joint: dict(id=30 if s.joint == 'rf_tc' else s.dxl_id) for s in
        shipped.servos.values()}}
    mine = load_servo_config(data)      # rf_tc renumbered 30: servo 1 is not the config's
    rows, summary, clean, table = _scan('phantomx', range(0, 32), config=mine)
    assert rows[1].problems == ['unexpected: not in the servo config'] and rows[1].joint == ''
    assert rows[30].problems == ['missing: does not answer'] and rows[30].joint == 'rf_tc'
    assert summary.startswith('17 of 18') and not clean


@pytest.mark.parametrize('name', ['phantomx', ''])
def test_calibration_by_hand_finds_a_reversed_servo(name, tmp_path):
    config = load_servo_config(name)
    flipped = config.servos['rm_ctr'].dxl_id
    _, sim, emu, bus, servos = rig(name, reverse_id=[flipped], limp=True)
    ref = [REFERENCE[j.rsplit('_', 1)[1]] for j in JOINT_NAMES]

    def hand(prompt):       # the user: the reference posture, then every joint +25 deg
        sim.data.qpos[:] = ref if prompt == PROMPT_REFERENCE else \
            [a + math.radians(25) for a in ref]
    limits = {j: (-3.0, 3.0) for j in JOINT_NAMES}
    result = guided(Joints(bus, config, limits).ticks, hand, config)
    back = write_copy(config, result, tmp_path / 'calibrated.yaml')
    step = 1 / config.model.ticks_per_rad
    for j in JOINT_NAMES:
        assert back.servos[j].direction == (-1 if j == 'rm_ctr' else 1) * \
            config.servos[j].direction
        assert back.servos[j].offset == pytest.approx(config.servos[j].offset, abs=step)
    # the calibrated config reads the joints as they are, the shipped one does not
    sim.data.qpos[:] = [a + 0.2 for a in ref]
    raw = read_ticks(bus)
    k = JOINT_NAMES.index('rm_ctr')
    assert back.servos['rm_ctr'].to_angle(raw[flipped][0]) == pytest.approx(ref[k] + 0.2,
                                                                            abs=step)
    assert config.servos['rm_ctr'].to_angle(raw[flipped][0]) == pytest.approx(ref[k] - 0.2,
                                                                              abs=step)


def test_fault_options_are_checked():
    with pytest.raises(SystemExit):
        _parser().parse_args(['--servo-link', 'a', '--sensor-link', 'b', '--wrong-model',
                              '5:ax99'])
    with pytest.raises(SystemExit):
        _parser().parse_args(['--servo-link', 'a', '--sensor-link', 'b', '--temperature',
                              '3'])
    args = emulator_args(temperature=[(3, 75.0)], voltage=8.0, faults_after=5.0)
    from hexapod_dynamixel_emulator.emulator import Faults
    f = Faults.from_args(args)
    assert f.readings(3, 1.0) == (12.0, 35.0) and f.readings(3, 6.0) == (8.0, 75.0)
    assert f.readings(4, 6.0) == (8.0, 35.0)
