"""hexapod_msgs built by colcon and exchanged between processes over Fast DDS."""
import math
import sys

from geometry_msgs.msg import Point, Vector3
from hexapod_msgs.msg import LegState, LegTarget
import pytest


def _target() -> LegTarget:
    m = LegTarget()
    m.header.stamp.sec, m.header.stamp.nanosec = 12, 350_000_000
    m.header.frame_id = 'base_link'
    m.leg = 'rm'
    m.phase = LegTarget.STANCE
    m.phase_progress = 0.35
    m.phase_index = 7
    m.phase_duration = 1.0
    m.foot_position = Point(x=0.01, y=-0.2, z=-0.09)
    m.phase_end_position = Point(x=0.0125, y=-0.21, z=-0.091)
    m.stance_velocity = Vector3(x=-0.015, y=0.0, z=0.0)
    m.step_height = 0.06
    m.stroke = 0.015
    return m


def _state() -> LegState:
    m = LegState()
    m.header.stamp.sec, m.header.stamp.nanosec = 3, 50_000_000
    m.header.frame_id = 'base_link'
    m.leg = 'lf'
    m.planned_phase = LegState.SWING
    m.phase = LegState.STANCE
    m.contact = True
    m.normal_force = 1.75
    m.early_touchdown = True
    m.touchdown_event = True
    m.impedance_offset = -1.2e-4
    m.reactive_offset = Vector3(x=0.001, y=-0.002, z=0.018)
    m.commanded_foot_position = Point(x=0.1, y=0.2, z=-0.07)
    m.joint_targets = [0.1, -0.5, math.pi / 3]
    m.ik_reachable = False
    m.inputs_missing = True
    return m


@pytest.mark.ros
@pytest.mark.parametrize('msg_type,make', [(LegTarget, _target), (LegState, _state)])
def test_every_field_survives_another_process(procs, ros_probe, msg_type, make):
    type_name = f'hexapod_msgs/msg/{msg_type.__name__}'
    procs.start('echo', [sys.executable, '-m', 'hexapod_interface.msg_echo', '--ros-args',
                         '-p', f'type:={type_name}', '-p', 'input:=/probe/in',
                         '-p', 'output:=/probe/out', '-p', 'decode:=true'])
    node = ros_probe.node
    received = []
    node.create_subscription(msg_type, '/probe/out', received.append, 10)
    pub = node.create_publisher(msg_type, '/probe/in', 10)
    assert ros_probe.spin_until(lambda: pub.get_subscription_count() > 0, 20.0), \
        procs.log_text('echo')
    sent = make()
    # publish until the echo answers (its subscription may match a little later)
    assert ros_probe.spin_until(lambda: bool(received) or pub.publish(sent), 10.0), \
        procs.log_text('echo')
    got = received[0]
    for field in msg_type.get_fields_and_field_types():
        a, b = getattr(got, field), getattr(sent, field)
        assert (list(a) == list(b)) if hasattr(a, 'tolist') else (a == b), field
    assert got == sent
    assert procs.dead() == []
