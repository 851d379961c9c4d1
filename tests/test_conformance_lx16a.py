"""The conformance suite on the LX-16A robot: the LX-16A driver (hexapod_lx16a) and its
emulator (hexapod_dynamixel_emulator.lx16a) at the driver's default rate; position measured,
no foot force, no IMU, no effort. The emulator answers at a pty's speed (--baud 0): with
the wire's time at 115200 baud emulated (the emulator sleeping until each answer is due) a
suite beside the other lane saw the driver at 6.6 of 12.5 Hz, and 9.8 once before; that the
wire's time fits the tick is the driver's wire_ms_per_tick (38.7 of 80 ms, the bytes
counted: test_lx16a_driver.py), a test of no wall clock."""
import dataclasses

from hexapod_conformance.conformance import driver_commands, report, run_suite
from hexapod_lx16a.bus import DEFAULT_RATE
from hexapod_lx16a.config import load_config
import pytest

pytestmark = [pytest.mark.ros, pytest.mark.realtime]


def test_the_lx16a_robot_conforms(tmp_path, capsys):
    setup, driver = driver_commands('lx16a', str(tmp_path))
    setup = [dataclasses.replace(s, argv=[*s.argv, '--baud', '0']) for s in setup]
    # a read waits 30 ms for its answer, not 10: the emulator shares a loaded machine (CI saw
    # 5 ticks in a row time out beside the other lane); on a robot the wire's time is the
    # bound, 2 ms a servo at 115200 baud
    driver = driver + ['-p', 'bus_timeout:=0.03']
    checks = run_suite(driver, setup, rate=DEFAULT_RATE, log_dir=str(tmp_path / 'logs'),
                       robot=load_config().robot)
    out = report(checks)
    log = tmp_path / 'logs' / 'driver.log'
    text = capsys.readouterr().out + '\ndriver log:\n' + (
        '\n'.join(log.read_text().splitlines()[-30:]) if log.is_file() else '(none)')
    assert out == 0, text
    claims = next(c for c in checks if c.name == 'capabilities announced')
    for said in ('foot_force none', 'imu False', 'effort none', 'position measured'):
        assert said in claims.detail, text
