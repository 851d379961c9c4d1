"""The LX-16A driver (hexapod_lx16a) against its emulator (lx16a.py, the wire's time at
115200 baud): through spoiled and lost answers and a one-wire echo it keeps every tick
measured and says what it has; an overheated servo and a low supply make it go safe with
the reading and the limit on /diagnostics; SIGTERM leaves every servo unloaded, as read back
over the wire once the driver is gone."""
import math
import signal
import sys

from diagnostic_msgs.msg import DiagnosticArray
from hexapod_dynamixel.capabilities import parse_announcement
from hexapod_dynamixel_emulator.links import wait_for_links
from hexapod_interface.ros_interface import INTERFACE_QOS, LATCHED_QOS
from hexapod_interface.topics import CAPABILITIES
from hexapod_lx16a import protocol as P
from hexapod_lx16a.bus import Bus
from hexapod_lx16a.config import load_config
import pytest
from sensor_msgs.msg import JointState
import serial
from std_msgs.msg import String

# the bus's reads time out on the wall clock: the real-time lane (CI saw 5 ticks in a row
# time out in the niced lane)
pytestmark = [pytest.mark.ros, pytest.mark.realtime]
PY = sys.executable


def _start(procs, tmp_path, *faults, params=()):
    link = tmp_path / 'lx16a'
    procs.start('emulator', [PY, '-m', 'hexapod_dynamixel_emulator.lx16a', '--servo-link',
                             str(link), *faults])
    assert wait_for_links([link], lambda: procs.procs['emulator'].poll() is None), \
        procs.log_text('emulator')
    # a read waits 30 ms for its answer (10 by default): the emulator shares 2 busy cores
    procs.start('driver', [PY, '-m', 'hexapod_lx16a.driver_node', '--ros-args', '-p',
                           f'port:={link}', '-p', 'bus_timeout:=0.03',
                           *[a for p in params for a in ('-p', p)]])
    return link


def _listen(probe):
    seen, states, caps = {}, [], []

    def on(msg):
        for st in msg.status:
            seen.update({kv.key: kv.value for kv in st.values}, message=st.message)
    probe.node.create_subscription(DiagnosticArray, '/diagnostics', on, 10)
    probe.node.create_subscription(JointState, '/joint_states', states.append, INTERFACE_QOS)
    probe.node.create_subscription(String, CAPABILITIES, caps.append, LATCHED_QOS)
    return seen, states, caps


def test_spoiled_answers_and_an_echo_are_read_through_and_it_says_what_it_has(
        procs, ros_probe, tmp_path):
    diag, states, caps = _listen(ros_probe)
    _start(procs, tmp_path, '--echo', '--corrupt-every', '97', '--drop-every', '211')
    assert ros_probe.spin_until(lambda: len(states) >= 40 and 'bus_ms_p95' in diag, 40), \
        procs.log_text('driver')
    assert int(diag['bus_read_errors']) > 0 and int(diag['checksum_errors']) > 0
    assert diag['message'] == 'ok' and diag['torque_enabled'] == 'True'
    assert float(diag['wire_ms_per_tick']) == pytest.approx(38.7, abs=0.2)
    js = states[-1]
    assert list(js.effort) == [0.0] * 18 and all(math.isfinite(v) for v in js.velocity)
    got = parse_announcement(caps[-1].data)
    assert (got['foot_force'], got['imu'], got['effort'], got['position']) == (
        'none', False, 'none', 'measured')
    assert (got['driver'], got['robot']) == ('lx16a_driver', 'phantomx')


@pytest.mark.parametrize('faults,params,said', [
    (['--temperature', '5:82'], [], 'servo 5 (lm_ctr) overheating: 82 C >= 80 C'),
    (['--voltage', '5.6', '--faults-after', '2'], ['min_voltage:=5.8'],
     'under-voltage: 5.6 V < 5.8 V')])
def test_a_servo_out_of_its_limits_makes_it_go_safe(procs, ros_probe, tmp_path, faults,
                                                    params, said):
    diag, _, _ = _listen(ros_probe)
    _start(procs, tmp_path, *faults, params=params)
    assert ros_probe.spin_until(lambda: said in diag.get('message', ''), 40), \
        procs.log_text('driver')
    assert diag['torque_enabled'] == 'False'
    assert any(k.startswith('health_fault_') for k in diag)
    assert procs.poll('driver') is None         # faulted, not dead: it still reports


def test_sigterm_leaves_every_servo_unloaded(procs, ros_probe, tmp_path):
    diag, states, _ = _listen(ros_probe)
    link = _start(procs, tmp_path)
    assert ros_probe.spin_until(lambda: diag.get('torque_enabled') == 'True' and
                                len(states) > 5, 40), procs.log_text('driver')
    driver = procs.procs['driver']
    driver.send_signal(signal.SIGTERM)
    assert driver.wait(timeout=20) == 0, procs.log_text('driver')
    ids = [s.servo_id for s in load_config().ordered()]
    with serial.Serial(str(link), P.BAUDRATE, timeout=0.002) as port:
        bus = Bus(port, 0.05)
        loaded = {i: bus.read(i, P.LOAD_OR_UNLOAD_READ) for i in ids}
    assert set(loaded.values()) == {0}, loaded      # 0: unloaded, None: no answer
