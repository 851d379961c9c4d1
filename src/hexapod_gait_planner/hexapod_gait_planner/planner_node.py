"""Gait planner node (the paper's high-level layer, Fig. 2).

On every /joint_states message (the robot's tick, stamped t_k) it sends each leg its target
for t_k on /legs/<leg>/target (hexapod_msgs/LegTarget). /cmd_vel (geometry_msgs/Twist:
linear.x, linear.y, angular.z in base_link) sets the body velocity; without it the robot
walks straight ahead with the configured stroke, the paper's experiment. A /cmd_vel older than
cmd_vel_timeout (sim time) stops the walk (feet step in place).

Beyond the paper (body.py), both off by default: with posture_control the planner also
listens to the six foot wrenches and /imu, with tip_over_guard to /imu. A tick is then
answered once its /joint_states, wrenches and IMU (all stamped t_k) are in: the guard halts
the walk beyond a tilt or tilt rate (ERROR on /diagnostics, with the angles), posture control
moves the stance feet and footholds by the torso's twist (posture.py). A tick whose inputs
are still incomplete input_timeout wall seconds after the first arrived is answered without
them (counted). With either, the planner reports on /diagnostics (status gait_planner).

Start-up (wait_for_legs): /joint_states is subscribed only once every target publisher is
matched to its subscribers (and, with posture control, the wrench and IMU subscriptions to
their publishers); once /joint_states is matched too, the planner says so on /graph/ready
(ros_interface.ReadinessGate).
"""
from __future__ import annotations

import time
from typing import Any, Dict, Optional

from geometry_msgs.msg import PoseStamped, Twist, TwistStamped, WrenchStamped
from hexapod_description.kinematics import LegKinematics
from hexapod_interface.ros_interface import declare, declare_param, Endpoints
from hexapod_interface.ros_interface import INTERFACE_QOS as QOS, guard_parameters
from hexapod_interface.ros_interface import PublisherWatch, ReadinessGate, reject_non_finite
from hexapod_interface.ros_interface import run_node
from hexapod_description.parameters import Param
from hexapod_description.robot import leg_joint_names, LEGS, load_robot, START_POSES
from hexapod_description.stamps import stamp_ns, stamp_s
from hexapod_interface.tick_inputs import TickInputs
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from hexapod_interface.topics import CMD_BODY_POSE, CMD_VEL, DIAGNOSTICS, IMU, JOINT_STATES
from hexapod_interface.topics import leg_target_topic, relative, SIT_DOWN, STAND_UP
from hexapod_interface.topics import wrench_topic
from std_srvs.srv import Trigger
from hexapod_msgs.msg import LegTarget
import numpy as np
import rclpy
from rclpy.clock import Clock, ClockType
from rcl_interfaces.msg import SetParametersResult
from rclpy.node import Node
from sensor_msgs.msg import Imu, JointState

from .gait import FootTarget, GaitPlanner, HALT_SETTLE, STANCE
from .messages import leg_target
from .body import BodyController, Senses
from .guard import TipOverGuard
from .parameters import GAIT_PARAMETERS, gait_params, GUARD_PARAMETERS, guard_params
from .parameters import POSTURE_PARAMETERS, posture_params
from .posture import BodyPose, euler_zyx, PostureController
from .standup import StandSit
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
        pose_publishers = declare(self, 'cmd_body_pose_publishers', -1, 'with posture '
                                  'control: publishers /cmd_body_pose may have (-1: any; 0: '
                                  'none, every command refused)', (-1, 1000), **ro)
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
        posture = {p.name: declare_param(self, p) for p in POSTURE_PARAMETERS}
        guard = {p.name: declare_param(self, p) for p in GUARD_PARAMETERS}
        self.input_timeout = declare(self, 'input_timeout', 0.25, 'posture control, tip-over '
                                     'guard: wall seconds to wait for a tick\'s wrenches and '
                                     'IMU before answering it without them', (1e-3, 60.0),
                                     **ro)
        start_pose = declare_param(self, Param(
            'start_pose', 'standing', 'the robot at the start: standing, or lying (it stands '
            'up first, then walks); lying also offers the /stand_up and /sit_down services',
            choices=tuple(START_POSES), read_only=True))
        stand_sit = declare(self, 'stand_sit', False, 'offer /stand_up and /sit_down '
                            '(std_srvs/Trigger) while standing too', **ro)
        max_joint_speed = declare(self, 'max_joint_speed', 1.0, 'stand-up, sit-down: the '
                                  'fastest joint (rad/s)', (0.05, 20.0), **ro)
        self.add_on_set_parameters_callback(self._on_set_parameters)
        guard_parameters(self)
        robot = load_robot(robot_file or None)
        home = {leg: robot.standing_foot(leg) for leg in LEGS}
        self.planner = GaitPlanner(params, home)
        self.kin = {leg: LegKinematics(robot, leg) for leg in LEGS}
        self.joint_names = {leg: leg_joint_names(leg) for leg in LEGS}
        self.body: Optional[BodyController] = None
        if posture['posture_control'] or guard['tip_over_guard']:
            self.body = BodyController(
                self.planner, self.kin,
                PostureController(posture_params(posture),
                                  -float(np.mean([h[2] for h in home.values()])))
                if posture['posture_control'] else None,
                TipOverGuard(guard_params(guard)) if guard['tip_over_guard'] else None)
        self.standsit: Optional[StandSit] = None
        self.stand_requests = self.sit_requests = 0
        if start_pose == 'lying' or stand_sit:
            self.standsit = StandSit(self.kin, np.array([home[leg] for leg in LEGS]),
                                     float(robot.lying_foot(LEGS[0])[2]), max_joint_speed,
                                     lying=start_pose == 'lying')
            self._stand_up_at_start = start_pose == 'lying'
            self.create_service(Trigger, relative(STAND_UP), self._on_stand_up)
            self.create_service(Trigger, relative(SIT_DOWN), self._on_sit_down)
        self._feet = None              # FK of the last tick's joint states (stand / sit)
        self._index = 0                # the newest phase index sent
        self.rejected_pose = 0         # body pose commands refused
        self.inputs_missing = 0        # ticks answered without their body inputs
        self.inputs_invalid = 0
        self._reported = None          # sim time of the last /diagnostics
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
        if self.body is not None and self.body.posture is not None:
            self.pose_publishers = PublisherWatch(None if pose_publishers < 0
                                                  else pose_publishers)
            self.create_subscription(PoseStamped, relative(CMD_BODY_POSE), self._on_body_pose,
                                     10, event_callbacks=self.pose_publishers.callbacks())
        self._tick_sub = None
        first = tuple((pub, self.target_subscribers) for pub in self.pubs.values())
        if self.body is not None:
            first += self._body_inputs()
        if self.body is not None or self.standsit is not None:
            self.pub_diagnostics = self.create_publisher(DiagnosticArray,
                                                         relative(DIAGNOSTICS), 10)
        self.gate = ReadinessGate(self, lambda: first if wait_for_legs else (),
                                  self._subscribe_ticks)
        self.get_logger().info(
            f'{params.gait} gait: swing {params.swing_period:g} s, stance '
            f'{params.stance:g} s, step height {params.step_height:g} m, stroke '
            f'{params.stroke:g} m, start at {params.start_time:g} s')

    def _body_inputs(self) -> Endpoints:
        """The body behaviours' inputs: the IMU and, for posture control, each foot's wrench,
        assembled per tick with the joint states (TickInputs); their subscriptions (one
        publisher each), and the /diagnostics publisher."""
        wrenches = LEGS if self.body.posture is not None else ()
        self.ticks = TickInputs(('joints', *wrenches, 'imu'))
        subs = [self.create_subscription(
            WrenchStamped, relative(wrench_topic(leg)),
            lambda msg, leg=leg: self._store(msg.header.stamp, leg, msg), QOS)
            for leg in wrenches]
        subs.append(self.create_subscription(
            Imu, relative(IMU), lambda msg: self._store(msg.header.stamp, 'imu', msg), QOS))
        self.create_timer(0.02, self._check_timeouts,
                          clock=Clock(clock_type=ClockType.STEADY_TIME))
        return tuple((sub, 1) for sub in subs)

    def _subscribe_ticks(self) -> Endpoints:
        self._tick_sub = self.create_subscription(JointState, relative(JOINT_STATES),
                                                  self._on_tick, QOS)
        return ((self._tick_sub, 1),)

    def _on_set_parameters(self, params):
        result = reject_non_finite(params)
        if not result.successful:
            return result
        for p in params:
            if p.name == 'gait' and p.value != self.planner.params.gait:
                try:
                    at = self.planner.request_gait(p.value, self._last_t or 0.0)
                except ValueError as e:
                    return SetParametersResult(successful=False, reason=str(e))
                self.get_logger().info(f'gait {self.planner.params.gait} -> {p.value} at '
                                       f'{at:.2f} s (every foot on the ground)')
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

    def _on_body_pose(self, msg: PoseStamped) -> None:
        """/cmd_body_pose: the torso's height (position.z) and attitude (orientation, ZYX) over
        its feet, frame base_link; refused with the reason, and counted, when foreign, not
        finite, in another frame, not a unit quaternion, beyond the bounds or out of reach."""
        o = msg.pose.orientation
        q = (o.w, o.x, o.y, o.z)
        if self.pose_publishers.intruded:
            reason = (f'{self.pose_publishers.current} publishers, this graph has '
                      f'{self.pose_publishers.expected}')
        elif msg.header.frame_id != 'base_link':
            reason = f'frame {msg.header.frame_id!r}, not base_link'
        elif not all(np.isfinite(q)) or abs(float(np.linalg.norm(q)) - 1.0) > 1e-3:
            reason = 'orientation not a finite unit quaternion'
        else:
            p = msg.pose.position
            roll, pitch, yaw = euler_zyx(q)
            try:
                if not all(np.isfinite((p.x, p.y))) or abs(p.x) > 1e-9 or abs(p.y) > 1e-9:
                    raise ValueError('only a height (position.z) is a body offset')
                self.body.command_pose(BodyPose(p.z, roll, pitch, yaw))
                return
            except ValueError as e:
                reason = str(e)
        self.rejected_pose += 1
        self.get_logger().warning(f'/cmd_body_pose refused: {reason} (count '
                                  f'{self.rejected_pose})', throttle_duration_sec=2.0)

    def _on_stand_up(self, request, response):
        self.stand_requests += 1
        try:
            if self._feet is None:
                raise ValueError('no joint states yet')
            end = self.standsit.stand_up(self._last_t, self._feet)
            response.success, response.message = True, f'standing up, up at {end:.2f} s'
        except ValueError as e:
            response.success, response.message = False, f'stand-up refused: {e}'
        self.get_logger().info(response.message)
        return response

    def _on_sit_down(self, request, response):
        self.sit_requests += 1
        try:
            self.standsit.sit_down(self._last_t or 0.0, after=HALT_SETTLE)
            self.planner.halt(self._last_t or 0.0)      # the feet put down, then the torso
            response.success, response.message = True, 'sitting down'
        except ValueError as e:
            response.success, response.message = False, f'sit-down refused: {e}'
        self.get_logger().info(response.message)
        return response

    def _on_tick(self, msg: JointState) -> None:
        if self.body is None:
            self._answer(msg.header.stamp, joints=msg)
        else:
            self._store(msg.header.stamp, 'joints', msg)

    def _store(self, stamp, key: str, msg) -> None:
        ns = stamp_ns(stamp)
        if key == 'joints' and ns <= self.ticks.answered:      # the clock went backwards
            self.ticks = TickInputs(self.ticks.keys)
        slot = self.ticks.add(ns, key, msg, time.monotonic())
        if slot is not None:
            self._answer(stamp, slot, slot['joints'])

    def _check_timeouts(self) -> None:
        for ns, slot in self.ticks.overdue(time.monotonic(), self.input_timeout):
            if 'joints' not in slot:        # no tick without its /joint_states
                continue
            self.inputs_missing += 1
            self.get_logger().warning(
                f'tick {ns * 1e-9:.3f} s: missing {", ".join(self.ticks.missing(slot))}; '
                f'answered without them (count {self.inputs_missing})',
                throttle_duration_sec=2.0)
            self._answer(slot['joints'].header.stamp, joints=slot['joints'])

    def _leg_joints(self, joints: JointState) -> Optional[Dict[str, np.ndarray]]:
        """Each leg's three joint positions from /joint_states (None without every one)."""
        index = {name: k for k, name in enumerate(joints.name)}
        try:
            return {leg: np.array([joints.position[index[j]] for j in self.joint_names[leg]])
                    for leg in LEGS}
        except (KeyError, IndexError):
            return None

    def _senses(self, slot: Dict[str, Any], legs: Optional[Dict[str, np.ndarray]]
                ) -> Optional[Senses]:
        """The tick's body inputs from its messages (None, counted, when they are unusable)."""
        o, w = slot['imu'].orientation, slot['imu'].angular_velocity
        problem = '/joint_states without every leg\'s joints'
        if legs is not None:
            senses = Senses(legs, [slot[leg].wrench.force.z if leg in slot else 0.0
                                   for leg in LEGS], (o.w, o.x, o.y, o.z), (w.x, w.y, w.z))
            problem = senses.problem()
        if problem:
            self.inputs_invalid += 1
            self.get_logger().warning(f'body inputs refused: {problem} (count '
                                      f'{self.inputs_invalid})', throttle_duration_sec=2.0)
            return None
        return senses

    def _report(self, t: float, now: bool = False) -> None:
        """The planner's status on /diagnostics: every second of sim time, and at once when
        the guard trips."""
        if not now and self._reported is not None and t - self._reported < 1.0:
            return
        self._reported = t
        trip = None if self.body is None else self.body.trip
        status = DiagnosticStatus(name='gait_planner', hardware_id='hexapod')
        status.level = DiagnosticStatus.ERROR if trip else (
            DiagnosticStatus.WARN if self.inputs_missing or self.inputs_invalid
            else DiagnosticStatus.OK)
        mode = 'walking' if self.standsit is None else self.standsit.mode
        status.message = f'tip-over guard: {trip.describe()}; walk halted' if trip else (
            'halted' if mode == 'walking' and self.planner.halted_at is not None else mode)
        values = dict(inputs_missing=self.inputs_missing, inputs_invalid=self.inputs_invalid,
                      rejected_cmd_vel=self.rejected_cmd_vel,
                      rejected_body_pose=self.rejected_pose)
        if self.standsit is not None:
            values.update(stand_up_requests=self.stand_requests,
                          sit_down_requests=self.sit_requests)
        if trip:
            values.update(halted_at=f'{trip.time:.3f}', roll=f'{trip.roll:.4f}',
                          pitch=f'{trip.pitch:.4f}', tilt_rate=f'{trip.tilt_rate:.3f}')
        posture = None if self.body is None else self.body.posture
        if posture is not None:
            ref = posture.reference
            values['body_pose'] = (f'{ref.height:.4f} {ref.roll:.4f} {ref.pitch:.4f} '
                                   f'{ref.yaw:.4f}')
            if posture.clearance is not None:
                values['clearance'] = f'{posture.clearance:.4f}'
        status.values = [KeyValue(key=k, value=str(v)) for k, v in values.items()]
        msg = DiagnosticArray(status=[status])
        msg.header.stamp = rclpy.time.Time(nanoseconds=int(round(t * 1e9))).to_msg()
        self.pub_diagnostics.publish(msg)

    def _answer(self, stamp, slot: Optional[Dict[str, Any]] = None,
                joints: Optional[JointState] = None) -> None:
        """Every leg's target of tick `stamp`; with posture control, the torso's twist from
        the tick's inputs (`slot`; None: none) applied first; while lying, standing up or
        sitting down, the feet of that transition instead."""
        if self.body is not None:
            self.ticks.answer(stamp_ns(stamp))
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
        legs = None if joints is None else self._leg_joints(joints)
        if self.body is not None:
            tripped = self.body.trip
            self.body.step(t, dt, None if slot is None else self._senses(slot, legs))
            if self.body.trip is not tripped:
                self.get_logger().error(f'tip-over guard: {self.body.trip.describe()}; walk '
                                        'halted, body lowered')
            self._report(t, now=self.body.trip is not tripped)
        if self.standsit is not None:
            self._report(t)
            if self._transition(stamp, t, legs):
                return
        for leg in LEGS:
            target = self.planner.target(leg, t)
            self._index = max(self._index, target.index)
            self.pubs[leg].publish(leg_target(leg, stamp, target))

    def _transition(self, stamp, t: float, legs: Optional[Dict[str, np.ndarray]]) -> bool:
        """Stand-up / sit-down: this tick's targets sent when a transition (or lying) has
        the feet (True); a stand-up that ends here starts the walk."""
        if legs is not None:
            self._feet = np.array([self.kin[leg].fk(legs[leg]) for leg in LEGS])
        if self._feet is None:
            return False
        if self._stand_up_at_start:
            self._stand_up_at_start = False
            end = self.standsit.stand_up(t, self._feet)
            self.get_logger().info(f'lying: standing up, up at {end:.2f} s')
        before = self.standsit.mode
        pos, vel, done = self.standsit.step(t, self._feet)
        if pos is None:
            return False
        if self.standsit.mode != before or done:     # a new phase for the legs
            self._index += 1
            self._report(t, now=True)
        if done:
            self.planner.restart(t, dict(zip(LEGS, pos)), self._index + 1)
            self.get_logger().info(f'standing at {t:.2f} s: walking')
        for k, leg in enumerate(LEGS):
            self.pubs[leg].publish(leg_target(leg, stamp, FootTarget(
                STANCE, 0.0, self._index, 0.0, pos[k], pos[k].copy(), vel[k],
                self.planner.params.step_height, 0.0)))
        return True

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
