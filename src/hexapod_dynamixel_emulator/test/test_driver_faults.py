"""The Dynamixel driver's torque off against the emulator: a voltage drop (PhantomX) and a
servo over its temperature limit (X series, the limit a parameter) go on /diagnostics with
their limits and switch the torque off; SIGTERM leaves every servo torque-off, as read
back over the wire once the driver is gone."""
import signal

from hexapod_dynamixel.bringup import servo_bus, torque_enabled
from hexapod_dynamixel.units import load_servo_config
import pytest
from test_driver_wire import _diag, _start as _start_x
from test_driver_wire_protocol1 import _listen, _start

pytestmark = pytest.mark.ros


def test_an_under_voltage_goes_safe_with_its_limit_on_diagnostics(procs, ros_probe, tmp_path):
    diag, states, _ = _listen(ros_probe)
    _start(procs, tmp_path, '--voltage', '8.5', '--faults-after', '2.0')
    assert ros_probe.spin_until(lambda: 'under-voltage' in diag.get('message', ''), 40), \
        procs.log_text('driver')
    assert diag['message'].endswith('under-voltage: 8.5 V < 9 V')     # AX-12A: 9.0-12.0 V
    assert diag['limit_min_voltage_v'] == '9' and diag['limit_max_temperature_c'] == '70'
    assert diag['torque_enabled'] == 'False'
    assert any(k.startswith('health_fault_') for k in diag)
    assert procs.poll('driver') is None         # faulted, not dead: it still reports


def test_a_servo_over_the_temperature_parameter_goes_safe(procs, ros_probe, tmp_path):
    diag = _diag(ros_probe)
    hot = load_servo_config('').servos['rm_fti']
    # 65 C: under the XM430's own alarm (80 C), over the limit this run sets
    _start_x(procs, tmp_path, '--temperature', f'{hot.dxl_id}:65',
             driver_params=['max_temperature:=60.0'])
    assert ros_probe.spin_until(lambda: 'overheating' in diag.get('message', ''), 40), \
        procs.log_text('driver')
    assert diag['message'] == f'servo {hot.dxl_id} (rm_fti) overheating: 65 C >= 60 C'
    assert diag['limit_max_temperature_c'] == '60' and diag['torque_enabled'] == 'False'
    assert diag['max_temperature_c'] == '65 (rm_fti)'
    assert 'hardware_error_rm_fti' not in diag       # the servo itself did not alarm


def test_sigterm_leaves_every_servo_torque_off(procs, ros_probe, tmp_path):
    diag, states, _ = _listen(ros_probe)
    _start(procs, tmp_path)
    assert ros_probe.spin_until(lambda: diag.get('torque_enabled') == 'True' and
                                len(states) > 5, 40), procs.log_text('driver')
    driver = procs.procs['driver']
    driver.send_signal(signal.SIGTERM)
    assert driver.wait(timeout=20) == 0, procs.log_text('driver')
    with servo_bus(load_servo_config('phantomx'), str(tmp_path / 'dxl')) as bus:
        torque = torque_enabled(bus)       # read before servo_bus switches it off itself
    assert len(torque) == 18 and set(torque.values()) == {0}, torque   # 0: off, None: no answer
