"""Transforms as tf2_msgs/TFMessage (no rclpy: messages are plain classes)."""
from __future__ import annotations

from typing import Any, Iterable

from geometry_msgs.msg import TransformStamped
from hexapod_description.robot_state import Transform
from tf2_msgs.msg import TFMessage


def transform_stamped(t: Transform, stamp: Any) -> TransformStamped:
    m = TransformStamped()
    m.header.stamp, m.header.frame_id, m.child_frame_id = stamp, t.parent, t.child
    v, r = m.transform.translation, m.transform.rotation
    v.x, v.y, v.z = (float(x) for x in t.translation)
    r.w, r.x, r.y, r.z = (float(x) for x in t.rotation)
    return m


def tf_message(transforms: Iterable[Transform], stamp: Any) -> TFMessage:
    return TFMessage(transforms=[transform_stamped(t, stamp) for t in transforms])
