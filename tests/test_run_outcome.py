"""A run says what happened (issue 20): the orchestrator runs an experiment while this test,
on the run's domain, does what a hostile user would; the run must not come out "ok" when it
was not the configured experiment, and must when the attack was refused."""
import subprocess
import sys
import time

from hexapod_description.robot import JOINT_NAMES
from hexapod_recording.bag import bag_info
import pytest
from rosgraph_msgs.msg import Clock
import yaml
from service_calls import call

pytestmark = pytest.mark.ros

CLI = [sys.executable, '-m', 'hexapod_cli.cli', '-q']


def _start(tmp_path, ros_env, **over):
    cfg = dict(name='attacked', scene='flat', duration=12.0, gait=dict(start_time=0.5))
    cfg.update(over)
    path = tmp_path / 'attacked.yaml'
    path.write_text(yaml.safe_dump(cfg))
    bag = tmp_path / 'bag'
    proc = subprocess.Popen([*CLI, 'run', str(path), '--bag', str(bag), '--composed'],
                            env=ros_env, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True)
    return proc, bag


def _await_sim_time(probe, t: float, proc) -> None:
    """Spin until the run's /clock passed t (the graph is up and walking)."""
    seen = []
    sub = probe.node.create_subscription(Clock, '/clock', lambda m: seen.append(
        m.clock.sec + m.clock.nanosec * 1e-9), 10)
    try:
        assert probe.spin_until(lambda: seen and seen[-1] > t or proc.poll() is not None,
                                120.0), 'the run never reached the attack'
        assert proc.poll() is None, proc.communicate()
    finally:
        probe.node.destroy_subscription(sub)


def _finish(proc):
    out, err = proc.communicate(timeout=180)
    return proc.returncode, out + err


def test_a_sim_reset_from_the_domain_fails_the_run_by_name(tmp_path, ros_env, ros_probe):
    from std_srvs.srv import Trigger
    # 40 s of sim, not 12: in lockstep the run outpaces the wall clock (12 s in 4.4 s on CI)
    # and the call, found by discovery on a busy machine, came after its end
    proc, bag = _start(tmp_path, ros_env, duration=40.0)
    client = ros_probe.node.create_client(Trigger, '/sim/reset')     # discovered meanwhile
    _await_sim_time(ros_probe, 3.0, proc)
    call(ros_probe, client, Trigger.Request(), lambda: proc.poll() is None)
    rc, text = _finish(proc)
    assert rc == 1 and 'not the configured run' in text and '/sim/reset' in text, text
    assert (bag / 'metadata.yaml').exists()          # the bag is kept, whole


def test_a_parameter_change_is_refused_and_the_run_stays_the_experiment(
        tmp_path, ros_env, ros_probe):
    from rcl_interfaces.msg import Parameter, ParameterType, ParameterValue
    from rcl_interfaces.srv import SetParameters
    proc, bag = _start(tmp_path, ros_env)
    _await_sim_time(ros_probe, 2.0, proc)
    client = ros_probe.node.create_client(SetParameters, '/leg_lf/set_parameters')
    request = SetParameters.Request(parameters=[Parameter(name='adaptive', value=ParameterValue(
        type=ParameterType.PARAMETER_BOOL, bool_value=False))])
    result = call(ros_probe, client, request).results[0]
    assert not result.successful and 'locked for this run' in result.reason
    rc, text = _finish(proc)
    assert rc == 0, text


def test_a_live_parameter_change_is_reported_with_the_run(tmp_path, ros_env, ros_probe):
    from rcl_interfaces.msg import Parameter, ParameterType, ParameterValue
    from rcl_interfaces.srv import SetParameters
    proc, bag = _start(tmp_path, ros_env, live_parameters=True)
    _await_sim_time(ros_probe, 2.0, proc)
    client = ros_probe.node.create_client(SetParameters, '/leg_lf/set_parameters')
    answer = call(ros_probe, client, SetParameters.Request(parameters=[Parameter(
        name='zeta', value=ParameterValue(type=ParameterType.PARAMETER_DOUBLE,
                                          double_value=0.5))]))
    assert answer.results[0].successful
    rc, text = _finish(proc)
    assert rc == 0 and 'parameter changes: /leg_lf zeta = 0.5 at' in text, text


@pytest.mark.parametrize('topic', ['/joint_commands', '/cmd_vel'])
def test_a_publisher_of_65_ms_is_caught(tmp_path, ros_env, ros_probe, topic):
    """The hostile case: ten publishers of about 65 ms each, between the graph checks."""
    from geometry_msgs.msg import Twist
    from sensor_msgs.msg import JointState
    proc, bag = _start(tmp_path, ros_env)
    _await_sim_time(ros_probe, 2.0, proc)
    node = ros_probe.node
    for _ in range(10):
        if topic == '/cmd_vel':
            pub = node.create_publisher(Twist, topic, 10)
            msg = Twist()
            msg.angular.z = 0.3
        else:
            pub = node.create_publisher(JointState, topic, 10)
            msg = JointState(name=list(JOINT_NAMES), position=[0.0] * len(JOINT_NAMES))
        end = time.monotonic() + 0.065
        while time.monotonic() < end:
            pub.publish(msg)
            ros_probe.executor.spin_once(timeout_sec=0.01)
        node.destroy_publisher(pub)
    rc, text = _finish(proc)
    assert rc == 1 and 'foreign' in text, text


def test_a_run_records_the_topics_it_is_told_to(tmp_path, ros_env):
    proc, bag = _start(tmp_path, ros_env, duration=3.0,
                       record=dict(topics=['/joint_states', '/clock', '/body/pose']))
    rc, text = _finish(proc)
    assert rc == 0, text
    info = bag_info(bag)
    assert {t: v['count'] for t, v in info['topics'].items()} == {
        '/joint_states': 61, '/clock': 61, '/body/pose': 61}
