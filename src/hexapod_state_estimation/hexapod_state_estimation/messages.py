"""The estimate as a nav_msgs/Odometry (REP-105: header odom, child base_link, the twist in
base_link), the same for the node and the in-process path of studies."""
from __future__ import annotations

from typing import Any

from nav_msgs.msg import Odometry
import numpy as np

from .estimator import Estimate

ODOM_FRAME = 'odom'
BASE_FRAME = 'base_link'


def odometry_message(stamp: Any, e: Estimate) -> Odometry:
    msg = Odometry()
    msg.header.stamp = stamp
    msg.header.frame_id = ODOM_FRAME
    msg.child_frame_id = BASE_FRAME
    p, q = msg.pose.pose.position, msg.pose.pose.orientation
    p.x, p.y, p.z = np.asarray(e.position, float).tolist()
    q.w, q.x, q.y, q.z = np.asarray(e.quat, float).tolist()
    msg.pose.covariance = np.asarray(e.pose_covariance, float).ravel().tolist()
    lin, ang = msg.twist.twist.linear, msg.twist.twist.angular
    lin.x, lin.y, lin.z = np.asarray(e.velocity, float).tolist()
    ang.x, ang.y, ang.z = np.asarray(e.angular_velocity, float).tolist()
    msg.twist.covariance = np.asarray(e.twist_covariance, float).ravel().tolist()
    return msg
