"""Gait planner node (the paper's high-level layer, Fig. 2).

On every /joint_states message (the robot's tick, stamped t_k) it sends each leg its target
for t_k on /legs/<leg>/target (hexapod_msgs/LegTarget). /cmd_vel (geometry_msgs/Twist:
linear.x, linear.y, angular.z in base_link) sets the body velocity; without it the robot
walks straight ahead with the configured stroke, the paper's experiment. A /cmd_vel older than
cmd_vel_timeout (sim time) stops the walk (feet step in place).

Start-up (wait_for_legs): /joint_states is subscribed only once every target publisher is
matched to its subscribers; once /joint_states is matched too, the planner says so on
/graph/ready (ros_interface.ReadinessGate).
"""
from __future__ import annotations

from geometry_msgs.msg import Twist
from hexapod_interface.ros_interface import declare, declare_param, Endpoints
from hexapod_interface.ros_interface import INTERFACE_QOS as QOS, guard_parameters
from hexapod_interface.ros_interface import PublisherWatch, ReadinessGate, reject_non_finite
from hexapod_interface.ros_interface import run_node
from hexapod_description.robot import LEGS, load_robot
from hexapod_description.stamps import stamp_s
from hexapod_interface.topics import CMD_VEL, JOINT_STATES, leg_target_topic, relative
from hexapod_msgs.msg import LegTarget
from rclpy.node import Node
from sensor_msgs.msg import JointState

from .gait import GaitPlanner
from .messages import leg_target
from .parameters import GAIT_PARAMETERS, gait_params


class GaitPlannerNode(Node):

    def __init__(self, **node_kwargs) -> None:
        super().__init__(node_kwargs.pop('node_name', 'gait_planner'), **node_kwargs)
        ro = dict(read_only=True)
        params = gait_params({p.name: declare_param(self, p) for p in GAIT_PARAMETERS})
        self.cmd_vel_timeout = declare(self, 'cmd_vel_timeout', 0.5, 'seconds after which a '
                                       '/cmd_vel is stale and the walk stops', (0.01, 1e6))
        robot_file = declare(self, 'robot_file', '', 'robot parameter YAML; empty: packaged',
                             **ro)
        wait_for_legs = declare(self, 'wait_for_legs', True, 'subscribe /joint_states (and so '
                                'start answering ticks) only once every leg target publisher '
                                'is matched: a lockstep driver then knows the chain is ready',
                                **ro)
        self.target_subscribers = declare(self, 'target_subscribers', 1, 'with wait_for_legs: '
                                          'matched subscriptions each target topic needs (the '
                                          'leg, plus e.g. a recorder)', **ro)
        cmd_vel_publishers = declare(self, 'cmd_vel_publishers', -1, 'publishers /cmd_vel may '
                                     'have (-1: any; 0: none, an experiment that walks its '
                                     'configured stroke: every /cmd_vel is refused)',
                                     (-1, 1000), **ro)
        self.add_on_set_parameters_callback(self._on_set_parameters)
        guard_parameters(self)
        robot = load_robot(robot_file or None)
        self.planner = GaitPlanner(params, {leg: robot.standing_foot(leg) for leg in LEGS})
        self.default_velocity = self.planner.velocity
        self._last_cmd_vel = None
        self.rejected_cmd_vel = 0
        self._last_t = None
        self.pubs = {leg: self.create_publisher(LegTarget, relative(leg_target_topic(leg)), QOS)
                     for leg in LEGS}
        self.cmd_vel_publishers = PublisherWatch(None if cmd_vel_publishers < 0
                                                 else cmd_vel_publishers)
        self.create_subscription(Twist, relative(CMD_VEL), self._on_cmd_vel, 10,
                                 event_callbacks=self.cmd_vel_publishers.callbacks())
        self._tick_sub = None
        first = tuple((pub, self.target_subscribers) for pub in self.pubs.values())
        self.gate = ReadinessGate(self, lambda: first if wait_for_legs else (),
                                  self._subscribe_ticks)
        self.get_logger().info(
            f'{params.gait} gait: swing {params.swing_period:g} s, stance '
            f'{params.stance:g} s, step height {params.step_height:g} m, stroke '
            f'{params.stroke:g} m, start at {params.start_time:g} s')

    def _subscribe_ticks(self) -> Endpoints:
        self._tick_sub = self.create_subscription(JointState, relative(JOINT_STATES),
                                                  self._on_tick, QOS)
        return ((self._tick_sub, 1),)

    def _on_set_parameters(self, params):
        result = reject_non_finite(params)
        if result.successful:
            for p in params:
                if p.name == 'cmd_vel_timeout':
                    self.cmd_vel_timeout = p.value
        return result

    def _on_cmd_vel(self, msg: Twist) -> None:
        if self.cmd_vel_publishers.intruded:
            self.rejected_cmd_vel += 1
            self.get_logger().error(
                f'/cmd_vel refused: {self.cmd_vel_publishers.current} publishers, this graph '
                f'has {self.cmd_vel_publishers.expected} (count {self.rejected_cmd_vel})',
                throttle_duration_sec=2.0)
            return
        try:
            self.planner.set_body_velocity(msg.linear.x, msg.linear.y, msg.angular.z)
        except ValueError as e:
            self.rejected_cmd_vel += 1
            self.get_logger().warning(f'/cmd_vel ignored: {e} (count {self.rejected_cmd_vel})',
                                      throttle_duration_sec=2.0)
            return
        self._last_cmd_vel = self.get_clock().now().nanoseconds

    def _on_tick(self, msg: JointState) -> None:
        stamp = msg.header.stamp
        t = stamp_s(stamp)
        if self._last_t is not None and t < self._last_t:
            self.get_logger().warning('time went backwards: gait restarted')
            self.planner.reset()
        self._last_t = t
        if self._last_cmd_vel is not None and \
                self.get_clock().now().nanoseconds - self._last_cmd_vel > \
                self.cmd_vel_timeout * 1e9:
            self.planner.set_body_velocity(0.0, 0.0, 0.0)
            self._last_cmd_vel = None
            self.get_logger().info('/cmd_vel stale: stepping in place')
        for leg in LEGS:
            self.pubs[leg].publish(leg_target(leg, stamp, self.planner.target(leg, t)))


def main(args=None) -> int:
    return run_node(GaitPlannerNode, 'gait_planner', args)


if __name__ == '__main__':
    raise SystemExit(main())
