"""A live run (live_parameters: true) reports what changed it and what it served (issue 33.1,
33.8): a parameter change from the first node's start, in the summary and in the bag; the
body-pose commands and stand/sit calls the planner served."""
import re
from typing import Any, Dict

import experiment_runs
from hexapod_bringup.orchestrator import CHANGES_TOPIC
from hexapod_recording.bag import decode_topics
import pytest
from service_calls import call

pytestmark = pytest.mark.ros


def _start(tmp_path, ros_env, **cfg: Any):
    """A live `hexapod run` of cfg (composed): the process and its bag."""
    return experiment_runs.start(tmp_path, ros_env, dict(name='live', scene='flat',
                                                         live_parameters=True, **cfg))


def _finish(proc) -> str:
    """What the run printed; it must be ok."""
    try:
        out, err = proc.communicate(timeout=180)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    assert proc.returncode == 0, out + err
    return out + err


def test_a_change_during_the_start_up_is_reported_and_in_the_bag(tmp_path, ros_env, ros_probe):
    """The change is made as soon as the node offers it (during the start-up, unless the
    probe is slower to discover the graph than the run is to start)."""
    from rcl_interfaces.msg import Parameter, ParameterType, ParameterValue
    from rcl_interfaces.srv import SetParameters
    # long enough that a probe slow to discover the graph (a busy machine) still finds it
    proc, bag = _start(tmp_path, ros_env, duration=20.0)
    client = ros_probe.node.create_client(SetParameters, '/leg_lf/set_parameters')
    answer = call(ros_probe, client, SetParameters.Request(parameters=[Parameter(
        name='omega_n', value=ParameterValue(type=ParameterType.PARAMETER_DOUBLE,
                                             double_value=10.0))]), lambda: proc.poll() is None)
    assert answer.results[0].successful
    text = _finish(proc)
    events = decode_topics(bag, [CHANGES_TOPIC])[CHANGES_TOPIC]
    changed = [(e.node, p.name, p.value.double_value) for _, e in events
               for p in e.changed_parameters]
    # each request the node accepted is a change: the call is sent again every 2 s until
    # answered, and a node of the composed graph found before the graph spins takes them
    # all at once when it starts (the same value each time)
    assert changed and set(changed) == {('/leg_lf', 'omega_n', 10.0)}, changed
    said = re.search(rf'{len(changed)} parameter changes: /leg_lf omega_n = 10\.0 '
                     r'(before the first tick|at ([\d.]+) s)', text)
    assert said, text
    # when: the leg's sim time then (0 before its first tick), the orchestrator's a tick apart
    stamp = events[0][0] * 1e-9
    assert abs(float(said.group(2) or 0.0) - stamp) < 0.2, (stamp, text)


def _planner_values(probe, seen: Dict[str, str]) -> Any:
    """A /diagnostics subscription keeping the planner's latest status values in `seen`."""
    from diagnostic_msgs.msg import DiagnosticArray

    def on_status(msg) -> None:
        for s in msg.status:
            if s.name == 'gait_planner':
                seen.update({kv.key: kv.value for kv in s.values})
    return probe.node.create_subscription(DiagnosticArray, '/diagnostics', on_status, 10)


def test_a_live_run_says_the_poses_and_calls_it_served(tmp_path, ros_env, ros_probe):
    from geometry_msgs.msg import PoseStamped
    from hexapod_bringup.outcome import served
    from std_srvs.srv import Trigger
    node, seen = ros_probe.node, {}     # seen: the planner's status values, the latest
    _planner_values(ros_probe, seen)
    clients = [node.create_client(Trigger, name) for name in ('/stand_up', '/sit_down')]
    pub = node.create_publisher(PoseStamped, '/cmd_body_pose', 10)
    proc, bag = _start(tmp_path, ros_env, duration=4.0, start_pose='lying',
                       posture=dict(posture_control=True))

    def alive() -> bool:
        return proc.poll() is None

    def counted(*keys: str) -> bool:
        return all(int(seen.get(k, 0)) >= 1 for k in keys)
    for client in clients:          # each call counted, taken or refused
        call(ros_probe, client, Trigger.Request(), alive, again=0.5)
    poses = [PoseStamped(), PoseStamped()]
    poses[0].header.frame_id, poses[1].header.frame_id = 'base_link', 'world'   # refused
    for pose in poses:
        pose.pose.orientation.w = 1.0
    while alive() and not counted('rejected_body_pose'):    # both heard, in their order
        for pose in poses:
            pub.publish(pose)
        ros_probe.spin_until(lambda: counted('rejected_body_pose') or not alive(), 1.0)
    assert ros_probe.spin_until(lambda: counted(
        'accepted_body_pose', 'stand_up_requests', 'sit_down_requests') or not alive(), 10.0)
    text = _finish(proc)
    diagnostics = decode_topics(bag, ['/diagnostics'])['/diagnostics']
    last = [s for _, m in diagnostics for s in m.status if s.name == 'gait_planner'][-1]
    values = {kv.key: kv.value for kv in last.values}
    assert all(int(values[k]) >= 1 for k in (
        'accepted_body_pose', 'rejected_body_pose', 'stand_up_requests',
        'sit_down_requests')), values
    assert served(values) in text, text
