"""hexapod_msgs/LegTarget -> LegTick and LegOutput -> LegState for the leg node (no rclpy:
messages are plain classes)."""
from __future__ import annotations

from typing import Optional

from hexapod_msgs.msg import LegState, LegTarget
import numpy as np

from .leg import LegOutput, LegTick


def leg_tick(msg: LegTarget, time: float = 0.0) -> LegTick:
    """The controller's tick from a target (at `time` s: the tick's stamp)."""
    return LegTick(time, msg.phase, msg.phase_progress, msg.phase_index,
                   np.array([msg.foot_position.x, msg.foot_position.y, msg.foot_position.z]),
                   np.array([msg.stance_velocity.x, msg.stance_velocity.y,
                             msg.stance_velocity.z]))


def leg_state(leg: str, stamp, joints: np.ndarray, out: Optional[LegOutput],
              missing: bool) -> LegState:
    """The LegState of a tick: its joint targets and, when the controller ran (`out`), what it
    did; `missing`: the tick was answered with a hold (an input missing or refused)."""
    s = LegState()
    s.header.stamp, s.header.frame_id = stamp, 'base_link'
    s.leg = leg
    s.inputs_missing = missing
    s.joint_targets = np.asarray(joints, float).tolist()
    s.ik_reachable = True
    if out is not None:
        s.planned_phase, s.phase = int(out.planned_phase), int(out.phase)
        s.contact, s.normal_force = bool(out.contact), float(out.normal_force)
        s.early_touchdown, s.touchdown_event = out.early_touchdown, out.touchdown_event
        s.impedance_offset = float(out.impedance_offset)
        r = s.reactive_offset
        r.x, r.y, r.z = out.reactive_offset.tolist()
        c = s.commanded_foot_position
        c.x, c.y, c.z = out.commanded_position.tolist()
        s.ik_reachable = out.ik_reachable
    return s
