"""The conformance suite on the Protocol 1.0 robot: the Dynamixel driver and the emulator on
the PhantomX's AX-12A servo config with its foot force estimated from the servos' loads
(no IMU), and a driver whose capabilities claim a sensor it does not publish."""
from pathlib import Path

from hexapod_conformance.conformance import driver_commands, report, run_suite
from hexapod_dynamixel.units import servo_config_path
import pytest
import yaml

pytestmark = [pytest.mark.ros, pytest.mark.realtime]


def test_the_phantomx_conforms(tmp_path, capsys):
    data = yaml.safe_load(Path(servo_config_path('phantomx')).read_text())
    data['capabilities']['foot_force'] = 'estimated'     # the estimate published, checked
    config = tmp_path / 'phantomx_estimated.yaml'
    config.write_text(yaml.safe_dump(data))
    setup, driver = driver_commands('dynamixel', str(tmp_path), servo_config=str(config))
    checks = run_suite(driver, setup, log_dir=str(tmp_path / 'logs'), robot='phantomx')
    out = report(checks)
    text = capsys.readouterr().out
    assert out == 0, text
    claims = next(c for c in checks if c.name == 'capabilities announced')
    assert 'foot_force estimated' in claims.detail and 'imu False' in claims.detail, text


def test_a_claimed_sensor_that_never_comes_fails(tmp_path):
    data = yaml.safe_load(Path(servo_config_path('phantomx')).read_text())
    data['capabilities']['imu'] = True          # an IMU it does not have
    lying = tmp_path / 'lying.yaml'
    lying.write_text(yaml.safe_dump(data))
    setup, driver = driver_commands('dynamixel', str(tmp_path), servo_config='phantomx')
    driver = driver + ['-p', f'servo_config:={lying}']      # the last value wins
    checks = {c.name: c for c in run_suite(driver, setup, log_dir=str(tmp_path / 'logs'),
                                           robot='phantomx')}
    kept = checks['the driver publishes what it claims, and nothing it disclaims']
    assert not kept.ok and '/imu' in kept.detail, kept.detail
