"""The Dynamixel driver's torque off on the PhantomX emulator: a voltage drop goes on
/diagnostics with its limit and switches the torque off; SIGTERM leaves every servo
torque-off, as read back over the wire once the driver is gone."""
import signal

import dynamixel_sdk as dxl
from hexapod_dynamixel.units import load_servo_config
import pytest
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


def test_sigterm_leaves_every_servo_torque_off(procs, ros_probe, tmp_path):
    diag, states, _ = _listen(ros_probe)
    _start(procs, tmp_path)
    assert ros_probe.spin_until(lambda: diag.get('torque_enabled') == 'True' and
                                len(states) > 5, 40), procs.log_text('driver')
    driver = procs.procs['driver']
    driver.send_signal(signal.SIGTERM)
    assert driver.wait(timeout=20) == 0, procs.log_text('driver')
    config = load_servo_config('phantomx')
    port = dxl.PortHandler(str(tmp_path / 'dxl'))
    assert port.openPort() and port.setBaudRate(config.baudrate)
    ph = dxl.PacketHandler(1.0)
    try:
        torque = {}
        for s in config.servos.values():
            for _ in range(3):
                value, result, _ = ph.read1ByteTxRx(port, s.dxl_id,
                                                    config.model.torque_enable)
                if result == dxl.COMM_SUCCESS:
                    torque[s.joint] = value
                    break
                port.clearPort()
    finally:
        port.closePort()
    assert len(torque) == 18 and not any(torque.values()), torque
