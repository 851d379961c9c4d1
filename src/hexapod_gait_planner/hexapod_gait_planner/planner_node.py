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

from geometry_msgs.msg import Twist, TwistStamped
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
from .velocity import VelocityCommand, VelocityLimits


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
        stamped = declare(self, 'cmd_vel_stamped', False, '/cmd_vel is geometry_msgs/'
                          'TwistStamped (frame base_link), as teleop_twist_keyboard and '
                          'twist_mux send it with stamped:=true; false: Twist', **ro)
        _L = VelocityLimits()
        limits = VelocityLimits(
            declare(self, 'max_linear_speed', _L.max_linear, '/cmd_vel: the largest vx, vy '
                    'walked (m/s; beyond: clamped; beyond 10 x: refused)', (1e-4, 1.0), **ro),
            declare(self, 'max_angular_speed', _L.max_angular, '/cmd_vel: the largest wz '
                    'walked (rad/s)', (1e-4, 5.0), **ro),
            declare(self, 'max_linear_accel', _L.max_linear_accel, '/cmd_vel: how fast vx, '
                    'vy follow a command (m/s^2)', (1e-4, 10.0), **ro),
            declare(self, 'max_angular_accel', _L.max_angular_accel, '/cmd_vel: how fast wz '
                    'follows a command (rad/s^2)', (1e-4, 50.0), **ro))
        self.add_on_set_parameters_callback(self._on_set_parameters)
        guard_parameters(self)
        robot = load_robot(robot_file or None)
        self.planner = GaitPlanner(params, {leg: robot.standing_foot(leg) for leg in LEGS})
        self.default_velocity = self.planner.velocity
        # the configured walk until a /cmd_vel arrives; from then on the commands, within limits
        self.velocity = VelocityCommand(limits, self.planner.velocity)
        self._commanded = False
        self._last_cmd_vel = None
        self.rejected_cmd_vel = 0
        self._last_t = None
        self.pubs = {leg: self.create_publisher(LegTarget, relative(leg_target_topic(leg)), QOS)
                     for leg in LEGS}
        self.cmd_vel_publishers = PublisherWatch(None if cmd_vel_publishers < 0
                                                 else cmd_vel_publishers)
        self.create_subscription(TwistStamped if stamped else Twist, relative(CMD_VEL),
                                 self._on_cmd_vel, 10,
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

    def _on_cmd_vel(self, msg) -> None:
        if self.cmd_vel_publishers.intruded:
            self.rejected_cmd_vel += 1
            self.get_logger().error(
                f'/cmd_vel refused: {self.cmd_vel_publishers.current} publishers, this graph '
                f'has {self.cmd_vel_publishers.expected} (count {self.rejected_cmd_vel})',
                throttle_duration_sec=2.0)
            return
        frame = msg.header.frame_id if isinstance(msg, TwistStamped) else ''
        twist = msg.twist if isinstance(msg, TwistStamped) else msg
        try:
            self.velocity.command(twist.linear.x, twist.linear.y, twist.angular.z, frame)
        except ValueError as e:
            self.rejected_cmd_vel += 1
            self.get_logger().warning(f'/cmd_vel refused: {e} (count {self.rejected_cmd_vel})',
                                      throttle_duration_sec=2.0)
            return
        self._commanded = True
        self._last_cmd_vel = self.get_clock().now().nanoseconds

    def _on_tick(self, msg: JointState) -> None:
        stamp = msg.header.stamp
        t = stamp_s(stamp)
        dt = 0.0 if self._last_t is None else t - self._last_t
        if self._last_t is not None and t < self._last_t:
            self.get_logger().warning('time went backwards: gait restarted')
            self.planner.reset()
        self._last_t = t
        if self._last_cmd_vel is not None and \
                self.get_clock().now().nanoseconds - self._last_cmd_vel > \
                self.cmd_vel_timeout * 1e9:
            self.velocity.stop()
            self._last_cmd_vel = None
            self.get_logger().info('/cmd_vel stale: slowing to step in place')
        if self._commanded and dt > 0:
            self._follow(dt)
        for leg in LEGS:
            self.pubs[leg].publish(leg_target(leg, stamp, self.planner.target(leg, t)))

    def _follow(self, dt: float) -> None:
        """The walk's velocity one tick closer to the command (VelocityCommand.step); one the
        gait cannot step (a stroke beyond MAX_STROKE) is held where it was."""
        before = self.velocity.current
        v = self.velocity.step(dt)
        if v == before:
            return
        try:
            self.planner.set_body_velocity(*v)
        except ValueError as e:
            self.velocity.current = before
            self.velocity.hold()
            self.rejected_cmd_vel += 1
            self.get_logger().warning(f'/cmd_vel held at {before}: {e}',
                                      throttle_duration_sec=2.0)


def main(args=None) -> int:
    return run_node(GaitPlannerNode, 'gait_planner', args)


if __name__ == '__main__':
    raise SystemExit(main())
