"""Goal follower node: parameters, topics, the WalkToPose action and one call of its core
(follower.GoalFollower, route.RouteRunner) per /odom message; the core decides everything.

- /odom (nav_msgs/Odometry, odom -> base_link): the only input of the control; every message
  is one step, answered at once on /cmd_vel (geometry_msgs/TwistStamped, base_link, stamped
  with the odometry's stamp), so the node runs at the estimator's rate and in lockstep with
  sim time. Without /odom it sends nothing, and the planner's cmd_vel_timeout stops the walk.
- /walk_to_pose (hexapod_msgs/action/WalkToPose): every goal is accepted and then either
  walked or ended at once with the reason (the result's code and message, as nav2 does):
  another frame than odom, NaN, out of reach, a tolerance out of bounds, no odometry yet. A
  valid goal preempts the running one (aborted, PREEMPTED). Feedback on every /odom.
- /goal_pose (geometry_msgs/PoseStamped in odom, RViz's and Foxglove's goal tools): a goal
  with the default tolerances, refused, preempting and counted alike.
- `route`: waypoints walked in order from route_start_time (route.py); a goal from the
  action or /goal_pose preempts the rest of it.
- /diagnostics (status goal_follower): on every goal's end, refusal and waypoint, with the
  counts and each waypoint's outcome (waypoint_<k>: a sentence; route: all of them as JSON,
  route.route_record, for a run's outcome).
"""
from __future__ import annotations

from typing import Dict, List, Optional

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import PoseStamped, TwistStamped
from hexapod_description.stamps import stamp_s
from hexapod_interface.ros_interface import declare, declare_param, guard_parameters
from hexapod_interface.ros_interface import INTERFACE_QOS as QOS, ReadinessGate, run_node
from hexapod_interface.topics import CMD_VEL, DIAGNOSTICS, GOAL_POSE, ODOM, relative
from hexapod_interface.topics import WALK_TO_POSE
from hexapod_msgs.action import WalkToPose
from nav_msgs.msg import Odometry
from rclpy.action import ActionServer, CancelResponse, GoalResponse
from rclpy.node import Node
from rclpy.task import Future
from rclpy.time import Time

from .follower import ACTIVE, BASE_FRAME, Code, Command, Goal, GoalFollower, odometry_pose
from .follower import Outcome, unit_yaw
from .parameters import FOLLOWER_PARAMETERS, follower_params, NODE_PARAMETERS
from .route import FOLLOWER_STATUS, parse_route_text, route_record, RouteRunner
from .route import WaypointResult

OK, WARN = 0, 1                    # diagnostic_msgs/DiagnosticStatus levels


def goal_of(msg: PoseStamped, position_tolerance: float = 0.0, yaw_tolerance: float = 0.0,
            ignore_yaw: bool = False) -> Goal:
    """The core's goal from a PoseStamped (yaw NaN where the orientation is no rotation)."""
    p, o = msg.pose.position, msg.pose.orientation
    return Goal(p.x, p.y, None if ignore_yaw else unit_yaw(o.w, o.x, o.y, o.z),
                position_tolerance, yaw_tolerance)


class ActionGoal:
    """An action goal as the follower's tag: its handle, and the future of its outcome."""

    def __init__(self, handle) -> None:
        self.handle = handle
        self.future = Future()


class GoalFollowerNode(Node):

    def __init__(self, **node_kwargs) -> None:
        super().__init__(node_kwargs.pop('node_name', 'goal_follower'), **node_kwargs)
        values = {p.name: declare_param(self, p) for p in FOLLOWER_PARAMETERS}
        own = {p.name: declare_param(self, p) for p in NODE_PARAMETERS}
        robot_file = declare(self, 'robot_file', '', 'robot parameter YAML (its standing feet: '
                             'the gait\'s stroke limit); empty: packaged', read_only=True)
        guard_parameters(self)
        self.follower = GoalFollower(follower_params(values, robot_file))
        try:
            route = parse_route_text(own['route'], self.follower.params.max_goal_distance)
        except ValueError as e:
            raise ValueError(f'parameter {e}') from None
        self.route = RouteRunner(self.follower, route, own['route_start_time']) \
            if route else None
        self.publish_idle = own['publish_idle']
        self.pose, self.t = None, 0.0
        self.bad_odometry = 0
        self.waypoints: Dict[str, str] = {}
        self.cmd_vel = self.create_publisher(TwistStamped, relative(CMD_VEL), QOS)
        self.diagnostics = self.create_publisher(DiagnosticArray, relative(DIAGNOSTICS), 10)
        self.odom_sub = self.create_subscription(Odometry, relative(ODOM), self._on_odom, QOS)
        self.create_subscription(PoseStamped, relative(GOAL_POSE), self._on_goal_pose, 10)
        self.server = ActionServer(self, WalkToPose, relative(WALK_TO_POSE), self._execute,
                                   goal_callback=lambda request: GoalResponse.ACCEPT,
                                   cancel_callback=self._on_cancel)
        self.gate = ReadinessGate(self, lambda: ((self.odom_sub, 1), (self.cmd_vel, 1)))
        p = self.follower.params
        self.get_logger().info(
            f'goal follower: up to {p.speed_fraction * p.max_linear:g} m/s, '
            f'{p.speed_fraction * p.max_angular:g} rad/s, tolerance {p.position_tolerance:g} '
            f'm, {p.yaw_tolerance:g} rad; route of {len(route)} waypoints')

    # ------------------------------------------------------------------------------- goals
    def _start(self, goal: Goal, frame: str, tag: object) -> Optional[Outcome]:
        """Refused (the outcome, counted and said), or started, preempting the running
        goal: an action's ends PREEMPTED, a route's rest is not walked."""
        refused = self.follower.refusal(goal, self.pose, frame)
        if refused is not None:
            self._status(WARN, refused.message)
            return refused
        route = self.route if self.route is not None and not self.route.ended else None
        route_ran = route is not None and route.running
        old = self.follower.tag
        before = self.follower.start(goal, self.t, tag)
        if before is not None and not route_ran:
            self._resolve(old, before)
        if route is not None:
            self._waypoints(route.preempted(before if route_ran and before else Outcome(
                False, Code.PREEMPTED, 'preempted by a newer goal', t=self.t)))
        self._status(OK, f'walking to ({goal.x:.3f}, {goal.y:.3f}'
                     f'{"" if goal.yaw is None else f", yaw {goal.yaw:.3f}"}) from {_source(tag)}'
                     + (f'; the goal before it: {before.message}' if before else ''))
        return None

    def _on_goal_pose(self, msg: PoseStamped) -> None:
        self._start(goal_of(msg), msg.header.frame_id, 'goal_pose')

    def _on_cancel(self, goal_handle) -> CancelResponse:
        tag = self.follower.tag
        if isinstance(tag, ActionGoal) and tag.handle is goal_handle:
            self._resolve(tag, self.follower.cancel(self.t, Code.CANCELED,
                                                    'canceled by its client'))
        return CancelResponse.ACCEPT

    async def _execute(self, goal_handle) -> WalkToPose.Result:
        """An action goal: walked until it ends (the future the odometry steps resolve)."""
        r = goal_handle.request
        tag = ActionGoal(goal_handle)
        refused = self._start(goal_of(r.target, r.position_tolerance, r.yaw_tolerance,
                                      r.ignore_yaw), r.target.header.frame_id, tag)
        if refused is not None:
            self._resolve(tag, refused)
        outcome: Outcome = await tag.future
        if outcome.reached:
            goal_handle.succeed()
        elif outcome.code == Code.CANCELED and goal_handle.is_cancel_requested:
            goal_handle.canceled()
        else:
            goal_handle.abort()
        return WalkToPose.Result(reached=outcome.reached, code=int(outcome.code),
                                 message=outcome.message, distance_remaining=outcome.distance,
                                 heading_remaining=outcome.heading, elapsed=outcome.elapsed)

    @staticmethod
    def _resolve(tag: object, outcome: Outcome) -> None:
        """An action goal's outcome, to its execute callback (other tags: nothing to do)."""
        if isinstance(tag, ActionGoal) and not tag.future.done():
            tag.future.set_result(outcome)

    # ----------------------------------------------------------------------------- control
    def _on_odom(self, msg: Odometry) -> None:
        """One step of the core; its command on /cmd_vel, feedback to an action goal."""
        p, o = msg.pose.pose.position, msg.pose.pose.orientation
        pose, why = odometry_pose(msg.header.frame_id, msg.child_frame_id, p.x, p.y,
                                  (o.w, o.x, o.y, o.z))
        if pose is None:
            self.bad_odometry += 1
            self.get_logger().warning(f'/odom refused: {why} (count {self.bad_odometry})',
                                      throttle_duration_sec=2.0)
            return
        self.pose, self.t = pose, stamp_s(msg.header.stamp)
        tag = self.follower.tag
        if self.route is not None:
            command, results = self.route.step(self.t, pose)
            self._waypoints(results)
        else:
            command = self.follower.step(self.t, pose)
        if command.outcome is not None and tag is not None and not isinstance(tag, tuple):
            self._resolve(tag, command.outcome)
            self._status(OK if command.outcome.reached else WARN,
                         f'goal from {_source(tag)}: {command.outcome.message}')
        elif command.phase in ACTIVE and isinstance(self.follower.tag, ActionGoal):
            self.follower.tag.handle.publish_feedback(WalkToPose.Feedback(
                phase=command.phase, distance_remaining=command.distance,
                heading_remaining=command.heading, elapsed=command.elapsed))
        if self.publish_idle or self.follower.tag is not None or command.vx or command.wz:
            self._publish(msg.header.stamp, command)

    def _publish(self, stamp, command: Command) -> None:
        out = TwistStamped()
        out.header.stamp, out.header.frame_id = stamp, BASE_FRAME
        out.twist.linear.x, out.twist.angular.z = command.vx, command.wz
        self.cmd_vel.publish(out)

    # --------------------------------------------------------------------------- reporting
    def _waypoints(self, results: List[WaypointResult]) -> None:
        for r in results:
            self.waypoints[f'waypoint_{r.index}'] = r.summary()
            self._status(OK if r.outcome.reached else WARN,
                         f'waypoint {r.index} {r.waypoint.as_list()}: {r.summary()}')
        if results and self.route is not None and self.route.ended:
            reached = sum(r.outcome.reached for r in self.route.results)
            self._status(OK if reached == len(self.route.waypoints) else WARN,
                         f'route ended: {reached} of {len(self.route.waypoints)} waypoints '
                         'reached')

    def _status(self, level: int, message: str) -> None:
        """The follower's status on /diagnostics (and the log): the counts and waypoints."""
        if level == OK:              # one call site per severity: rclpy's logger wants it
            self.get_logger().info(message)
        else:
            self.get_logger().warning(message)
        values = {**{k: str(v) for k, v in self.follower.counts.items()},
                  'bad_odometry': str(self.bad_odometry), **self.waypoints}
        if self.route is not None:
            values['route'] = route_record(self.route.results)
        msg = DiagnosticArray(status=[DiagnosticStatus(
            name=FOLLOWER_STATUS, hardware_id='hexapod', level=bytes([level]),
            message=message, values=[KeyValue(key=k, value=v) for k, v in values.items()])])
        msg.header.stamp = Time(nanoseconds=int(round(self.t * 1e9))).to_msg()
        self.diagnostics.publish(msg)

    def close(self) -> None:
        """At shutdown (run_node's finish_node): the running goal ends SHUTDOWN."""
        tag = self.follower.tag
        outcome = self.follower.cancel(self.t, Code.SHUTDOWN, 'the follower shut down')
        if outcome is not None:
            self._resolve(tag, outcome)


def _source(tag: object) -> str:
    if tag == 'goal_pose':
        return GOAL_POSE
    return f'route waypoint {tag[1]}' if isinstance(tag, tuple) else WALK_TO_POSE


def main(args=None) -> int:
    return run_node(GoalFollowerNode, 'goal_follower', args)


if __name__ == '__main__':
    raise SystemExit(main())
