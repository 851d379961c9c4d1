"""State estimator node: /odom (nav_msgs/Odometry, REP-105's odom -> base_link) from the robot
interface alone, one call of its core (estimator.StateEstimator) per tick.

For each tick t_k it waits for its inputs stamped t_k: /joint_states, the six
/feet/<leg>/wrench and /imu (hexapod_interface.tick_inputs); then publishes the estimate
stamped t_k on /odom. A tick still incomplete input_timeout wall seconds after its first input
arrived is skipped (counted; the next complete tick spans both periods), and an input the core
refuses (not finite, absurd, wrong names or lengths) is counted and logged. An IMU message whose
orientation_covariance[0] is -1 has no orientation (REP-145): the core does without it.
It never publishes TF itself: the state publisher puts odom -> base_link into its one /tf
message of the tick (hexapod_state_publisher), so that base_link keeps one parent.

Start-up (ReadinessGate): the inputs are subscribed once /odom has odom_subscribers matched
subscriptions (a recorder, the state publisher), then the node says so on /graph/ready.
"""
from __future__ import annotations

import time
from typing import Any, Dict

from geometry_msgs.msg import WrenchStamped
from hexapod_description.robot import JOINT_NAMES, LEGS, load_robot
from hexapod_description.stamps import stamp_ns
from hexapod_interface.ros_interface import declare, declare_param, Endpoints, INTERFACE_QOS
from hexapod_interface.ros_interface import guard_parameters, ReadinessGate, run_node
from hexapod_interface.tick_inputs import TickInputs
from hexapod_interface.topics import IMU, JOINT_STATES, ODOM, relative, wrench_topic
from nav_msgs.msg import Odometry
import numpy as np
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from sensor_msgs.msg import Imu, JointState

from .estimator import ImuReading, StateEstimator
from .parameters import ESTIMATOR_PARAMETERS
from .messages import odometry_message

KEYS = ('joints', 'imu', *LEGS)


def imu_reading(msg: Imu) -> ImuReading:
    """The core's IMU reading of a message (no orientation when REP-145 says so)."""
    o, g, a = msg.orientation, msg.angular_velocity, msg.linear_acceleration
    quat = None if msg.orientation_covariance[0] == -1.0 else np.array([o.w, o.x, o.y, o.z])
    return ImuReading(np.array([g.x, g.y, g.z]), np.array([a.x, a.y, a.z]), quat)


class StateEstimatorNode(Node):

    def __init__(self, **node_kwargs) -> None:
        super().__init__(node_kwargs.pop('node_name', 'state_estimator'), **node_kwargs)
        ro = dict(read_only=True)
        values = {p.name: declare_param(self, p) for p in ESTIMATOR_PARAMETERS}
        robot_file = declare(self, 'robot_file', '', 'robot parameter YAML; empty: packaged',
                             **ro)
        odom_subscribers = declare(self, 'odom_subscribers', 0, 'matched subscriptions /odom '
                                   'needs before the inputs are subscribed (a recorder, the '
                                   'state publisher)', **ro)
        self.input_timeout = declare(self, 'input_timeout', 0.25, "wall seconds to wait for "
                                     "a tick's missing inputs before skipping it", **ro)
        guard_parameters(self)
        self.core = StateEstimator(load_robot(robot_file or None), values)
        self.ticks = TickInputs(KEYS)
        self.skipped = 0
        self._index: Dict[tuple, list] = {}
        self.pub = self.create_publisher(Odometry, relative(ODOM), INTERFACE_QOS)
        self.create_timer(0.05, self._check_timeouts,
                          clock=Clock(clock_type=ClockType.STEADY_TIME))
        self._subs: list = []
        self.gate = ReadinessGate(self, lambda: ((self.pub, odom_subscribers),),
                                  self._subscribe)
        self.get_logger().info(f'attitude {values["attitude"]}, contact above '
                               f'{values["force_threshold"]:g} N')

    def _subscribe(self) -> Endpoints:
        q = INTERFACE_QOS
        self._subs = [self.create_subscription(
            WrenchStamped, relative(wrench_topic(leg)),
            lambda msg, leg=leg: self._store(msg.header.stamp, leg, msg.wrench.force.z), q)
            for leg in LEGS]
        self._subs.append(self.create_subscription(
            Imu, relative(IMU), lambda msg: self._store(msg.header.stamp, 'imu', msg), q))
        self._subs.append(self.create_subscription(JointState, relative(JOINT_STATES),
                                                   self._on_joints, q))
        return tuple((s, 1) for s in self._subs)

    def _on_joints(self, msg: JointState) -> None:
        names = tuple(msg.name)
        index = self._index.get(names)
        if index is None:
            missing = [j for j in JOINT_NAMES if j not in names]
            if missing:
                return self._refuse(f'/joint_states: missing {", ".join(missing[:3])}', True)
            index = self._index[names] = [names.index(j) for j in JOINT_NAMES]
        if len(msg.position) != len(names):
            return self._refuse('/joint_states: mismatched lengths', True)
        self._store(msg.header.stamp, 'joints', [msg.position[i] for i in index])

    def _store(self, stamp: Any, key: str, value: Any) -> None:
        ns = stamp_ns(stamp)
        slot = self.ticks.add(ns, key, value, time.monotonic())
        if slot is None:
            return
        self.ticks.answer(ns)
        try:
            estimate = self.core.tick(ns, slot['joints'], [slot[leg] for leg in LEGS],
                                      imu_reading(slot['imu']))
        except ValueError as e:
            return self._refuse(str(e))
        self.pub.publish(odometry_message(stamp, estimate))

    def _refuse(self, why: str, count: bool = False) -> None:
        """Log a refused input (`count`: one the core did not see, counted here)."""
        self.core.counts.refused += count
        self.get_logger().warning(f'input refused: {why} (refused {self.core.counts.refused}'
                                  f', skipped {self.skipped})', throttle_duration_sec=2.0)

    def _check_timeouts(self) -> None:
        for ns, slot in self.ticks.overdue(time.monotonic(), self.input_timeout):
            self.skipped += 1
            self.get_logger().warning(
                f'tick {ns * 1e-9:.3f} s: missing {", ".join(self.ticks.missing(slot))}; '
                f'skipped ({self.skipped})', throttle_duration_sec=2.0)


def main(args=None) -> int:
    return run_node(StateEstimatorNode, 'state_estimator', args)


if __name__ == '__main__':
    raise SystemExit(main())
