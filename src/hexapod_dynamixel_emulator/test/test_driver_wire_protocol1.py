"""The Dynamixel driver on the Protocol 1.0 PhantomX (AX-12A) against the emulator: checksum
errors and lost packets retried, an overload in the status error byte makes it go safe,
what it says it has (no foot force, no IMU) on /robot/capabilities, latched, and, with the
config's foot_force estimated, the feet's forces it estimates where load cells' would be."""
import sys

from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import WrenchStamped
from hexapod_description.robot import LEGS, load_robot
from hexapod_dynamixel.capabilities import parse_announcement
from hexapod_dynamixel_emulator.links import wait_for_links
from hexapod_interface.ros_interface import INTERFACE_QOS, LATCHED_QOS
from hexapod_interface.topics import CAPABILITIES, wrench_topic
import pytest
from sensor_msgs.msg import JointState
from std_msgs.msg import String

pytestmark = pytest.mark.ros
PY = sys.executable


def estimated_phantomx(tmp_path) -> str:
    """The PhantomX's servo config with its foot force estimated (capabilities.foot_force)."""
    import yaml
    from hexapod_dynamixel.units import servo_config_path
    data = yaml.safe_load(servo_config_path('phantomx').read_text())
    data['capabilities']['foot_force'] = 'estimated'
    path = tmp_path / 'phantomx_estimated.yaml'
    path.write_text(yaml.safe_dump(data))
    return str(path)


def _start(procs, tmp_path, *faults, config='phantomx'):
    """The emulated PhantomX and its driver; the driver's max_failed_ticks at 50 (2.5 s):
    beside a busy machine the emulator's bus can miss five ticks in a row, which is the
    driver's bus watchdog working (the Safety's test_faults.py), not what these test."""
    servo, board = tmp_path / 'dxl', tmp_path / 'board'
    procs.start('emulator', [PY, '-m', 'hexapod_dynamixel_emulator.emulator', '--servo-link',
                             str(servo), '--sensor-link', str(board), '--servo-config',
                             config, *faults])
    assert wait_for_links([servo, board], lambda: procs.procs['emulator'].poll() is None), \
        procs.log_text('emulator')
    procs.start('driver', [PY, '-m', 'hexapod_dynamixel.driver_node', '--ros-args', '-p',
                           f'port:={servo}', '-p', f'servo_config:={config}',
                           '-p', 'max_failed_ticks:=50'])


def _listen(probe):
    seen, states, caps = {}, [], []

    def on(msg):
        for st in msg.status:
            seen.update({kv.key: kv.value for kv in st.values}, message=st.message)
    probe.node.create_subscription(DiagnosticArray, '/diagnostics', on, 10)
    probe.node.create_subscription(JointState, '/joint_states', states.append, INTERFACE_QOS)
    probe.node.create_subscription(String, CAPABILITIES, caps.append, LATCHED_QOS)
    return seen, states, caps


def test_checksum_errors_are_retried_and_the_robot_says_what_it_has(procs, ros_probe,
                                                                    tmp_path):
    diag, states, caps = _listen(ros_probe)
    _start(procs, tmp_path, '--corrupt-every', '97', '--drop-every', '211')
    # 60 ticks through the errors (how fast is the machine's, not the driver's: no timing)
    assert ros_probe.spin_until(lambda: len(states) >= 60, 40), procs.log_text('driver')
    ros_probe.spin_until(lambda: False, 1.2)
    assert int(diag['bus_read_errors']) > 0
    assert diag['message'] == 'ok' and diag['torque_enabled'] == 'True'
    got = parse_announcement(caps[-1].data)
    assert (got['robot'], got['foot_force'], got['imu']) == ('phantomx', 'none', False)
    assert any(abs(e) > 0 for e in states[-1].effort)        # the AX's present load


def test_the_feet_are_estimated_at_the_joints_stamps(procs, ros_probe, tmp_path):
    """Standing still (the servos hold the standing keyframe), the feet's estimated normal
    loads carry the robot's weight; every wrench is a tick's: its foot's frame, a
    /joint_states stamp, no moment."""
    diag, states, _ = _listen(ros_probe)
    feet = {leg: [] for leg in LEGS}
    for leg in LEGS:
        ros_probe.node.create_subscription(WrenchStamped, wrench_topic(leg),
                                           feet[leg].append, INTERFACE_QOS)
    _start(procs, tmp_path, config=estimated_phantomx(tmp_path))
    assert ros_probe.spin_until(lambda: min(len(f) for f in feet.values()) >= 40, 40), \
        procs.log_text('driver')
    stamps = {(m.header.stamp.sec, m.header.stamp.nanosec) for m in states}
    for leg, msgs in feet.items():
        assert all(m.header.frame_id == f'{leg}_foot' for m in msgs)
        # (within the states heard: the probe's two readers match the driver at their own
        # moments, so the first and last of either can be the other's unheard)
        mine = [(m.header.stamp.sec, m.header.stamp.nanosec) for m in msgs]
        inside = [s for s in mine if min(stamps) <= s <= max(stamps)]
        assert len(inside) >= 30 and all(s in stamps for s in inside)
        assert not any(m.wrench.torque.x or m.wrench.torque.y or m.wrench.torque.z
                       for m in msgs)
    px = load_robot('phantomx')
    weight = -px.sim['gravity'] * px.total_mass       # 16.7 N; measured 16.3-16.4 N
    total = [sum(feet[leg][-k].wrench.force.z for leg in LEGS) for k in range(1, 11)]
    assert all(0.9 * weight < z < 1.1 * weight for z in total), (weight, total, diag)


def test_an_ax_overload_makes_the_driver_go_safe(procs, ros_probe, tmp_path):
    diag, _, _ = _listen(ros_probe)
    _start(procs, tmp_path, '--overload-id', '16', '--overload-after', '2.0')
    assert ros_probe.spin_until(lambda: 'overload' in diag.get('message', ''), 40), \
        procs.log_text('driver')
    ros_probe.spin_until(lambda: False, 1.5)
    assert diag['torque_enabled'] == 'False'
    assert diag['hardware_error_lm_ctr'] == 'overload'       # id 16: the left middle femur
    assert procs.procs['driver'].poll() is None
