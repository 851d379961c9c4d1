"""Leg controller node, one process per leg (the paper's low-level layer, Fig. 2).

For each tick t_k it waits for its three inputs stamped t_k: the planner's target
(/legs/<leg>/target), its foot wrench (/feet/<leg>/wrench) and /joint_states; then runs the
contact detection, the impedance model and the IK (leg.py) and publishes its three joint
targets on /joint_commands and its state on /legs/<leg>/state, both stamped t_k. If some input
of a tick is still missing input_timeout wall seconds after the first one arrived (or is
invalid: NaN, wrong names), it answers that tick with its last command and
inputs_missing: true, so that a lockstep simulation never waits on a leg.

Start-up (wait_for_driver): /joint_states is subscribed only once this leg's commands and
state are matched to their subscribers and its target and wrench subscriptions to their
publishers, each from this side; once /joint_states is matched too, the leg says so on
/graph/ready (ros_interface.ReadinessGate).
"""
from __future__ import annotations

from dataclasses import replace
import time
from typing import Optional

from geometry_msgs.msg import WrenchStamped
from hexapod_description.kinematics import LegKinematics
from hexapod_description.parameters import CONTROL_RATE
from hexapod_description.robot import check_leg, leg_joint_names, load_robot
from hexapod_interface.ros_interface import declare, declare_param, Endpoints, INTERFACE_QOS
from hexapod_interface.ros_interface import guard_parameters, ReadinessGate
from hexapod_interface.ros_interface import reject_non_finite, run_node
from hexapod_description.stamps import stamp_ns
from hexapod_interface.tick_inputs import TickInputs
from hexapod_interface.topics import JOINT_COMMANDS, JOINT_STATES, leg_state_topic
from hexapod_interface.topics import leg_target_topic, relative, wrench_topic
from hexapod_msgs.msg import LegState, LegTarget
import numpy as np
import rclpy
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from rcl_interfaces.msg import SetParametersResult
from sensor_msgs.msg import JointState

from .leg import LegController, LegParams
from .messages import leg_state, leg_tick
from .parameters import DYNAMIC, LEG_PARAMETERS, leg_params


class LegControllerNode(Node):

    def __init__(self, **node_kwargs) -> None:
        super().__init__(node_kwargs.pop('node_name', 'leg_controller'), **node_kwargs)
        ro = dict(read_only=True)
        self.leg = check_leg(declare(self, 'leg', 'lf', 'leg name: lf lm lr rf rm rr', **ro))
        for param in LEG_PARAMETERS:
            setattr(self, param.name, declare_param(self, param))
        rate = declare_param(self, CONTROL_RATE)
        robot_file = declare(self, 'robot_file', '', 'robot parameter YAML; empty: packaged',
                             **ro)
        wait_for_driver = declare(self, 'wait_for_driver', True, 'subscribe /joint_states only '
                                  'once every other endpoint of this leg is matched, so that '
                                  'a lockstep driver knows this leg is ready', **ro)
        self.command_subscribers = declare(self, 'command_subscribers', 1, 'with '
                                           'wait_for_driver: matched subscriptions '
                                           '/joint_commands needs (the driver, plus e.g. a '
                                           'recorder)', **ro)
        self.state_subscribers = declare(self, 'state_subscribers', 0, 'with wait_for_driver: '
                                         'and the state topic', **ro)
        self.dt = 1.0 / rate
        self.kin = LegKinematics(load_robot(robot_file or None), self.leg)
        self.joints = leg_joint_names(self.leg)
        self.controller = LegController(self.kin, self._leg_params(), self.dt)
        self.add_on_set_parameters_callback(self._on_set_parameters)
        guard_parameters(self)

        self.ticks = TickInputs()
        self._last_command: Optional[np.ndarray] = None
        self._last_joints: Optional[np.ndarray] = None
        self._joint_index = None
        self.missed = 0
        self.invalid = 0

        qos = INTERFACE_QOS
        self.pub_cmd = self.create_publisher(JointState, relative(JOINT_COMMANDS), qos)
        self.pub_state = self.create_publisher(LegState, relative(leg_state_topic(self.leg)), qos)
        sub_target = self.create_subscription(LegTarget, relative(leg_target_topic(self.leg)),
                                              self._on_target, qos)
        sub_wrench = self.create_subscription(WrenchStamped, relative(wrench_topic(self.leg)),
                                              self._on_wrench, qos)
        steady = Clock(clock_type=ClockType.STEADY_TIME)
        self.create_timer(0.02, self._check_timeouts, clock=steady)
        first = ((self.pub_cmd, self.command_subscribers),
                 (self.pub_state, self.state_subscribers), (sub_target, 1), (sub_wrench, 1))
        self.gate = ReadinessGate(self, lambda: first if wait_for_driver else (),
                                  self._subscribe_joints)
        self.get_logger().info(
            f'leg {self.leg}: adaptive {self.adaptive}, omega_n {self.omega_n:g}, zeta '
            f'{self.zeta:g}, threshold {self.force_threshold:g} N, {rate:g} Hz')

    def _subscribe_joints(self) -> Endpoints:
        sub = self.create_subscription(JointState, relative(JOINT_STATES), self._on_joints,
                                       INTERFACE_QOS)
        return ((sub, 1),)

    # ------------------------------------------------------------------------ parameters
    def _leg_params(self, **override) -> LegParams:
        return leg_params({**{p.name: getattr(self, p.name) for p in LEG_PARAMETERS},
                           **override}, self.dt)

    def _on_set_parameters(self, params) -> SetParametersResult:
        result = reject_non_finite(params)
        values = {p.name: p.value for p in params if p.name in DYNAMIC}
        if not result.successful or not values:
            return result
        try:
            controller = LegController(self.kin, self._leg_params(**values), self.dt)
        except ValueError as e:
            return SetParametersResult(successful=False, reason=str(e))
        for k, v in values.items():
            setattr(self, k, v)
        # takes effect from the next tick, from a fresh controller state
        self.controller = controller
        return result

    # ---------------------------------------------------------------------------- inputs
    def _store(self, stamp, key: str, value) -> None:
        ns = stamp_ns(stamp)
        slot = self.ticks.add(ns, key, value, time.monotonic())
        if slot is not None:
            self._answer(ns, slot)

    def _on_target(self, msg: LegTarget) -> None:
        if msg.leg != self.leg:
            self._invalid(f'target for {msg.leg!r}')
            return
        tick = leg_tick(msg)        # its time is set when the tick is answered
        problem = self.controller.input_problem(tick=tick)
        if problem:
            self._invalid(problem)
            return
        self._store(msg.header.stamp, 'target', (msg, tick))

    def _on_wrench(self, msg: WrenchStamped) -> None:
        f = msg.wrench.force
        force = np.array([f.x, f.y, f.z])
        problem = self.controller.input_problem(force=force)
        if problem:
            self._invalid(problem)
            return
        self._store(msg.header.stamp, 'wrench', force)

    def _on_joints(self, msg: JointState) -> None:
        if self._joint_index is None or len(msg.name) <= max(self._joint_index) or \
                tuple(msg.name[i] for i in self._joint_index) != self.joints:
            try:
                self._joint_index = [list(msg.name).index(j) for j in self.joints]
            except ValueError:
                self._joint_index = None
                self._invalid(f'/joint_states without {", ".join(self.joints)}')
                return
        if len(msg.position) != len(msg.name):
            self._invalid('/joint_states with mismatched lengths')
            return
        q = np.array([msg.position[i] for i in self._joint_index])
        problem = self.controller.input_problem(joints=q)
        if problem:
            self._invalid(f'/joint_states: {problem}')
            return
        self._last_joints = q
        self._store(msg.header.stamp, 'joints', q)

    def _invalid(self, what: str) -> None:
        self.invalid += 1
        self.get_logger().warning(f'invalid input ignored: {what} (count {self.invalid})',
                                  throttle_duration_sec=2.0)

    # --------------------------------------------------------------------------- outputs
    def _answer(self, ns: int, slot: dict) -> None:
        msg, tick = slot['target']
        out = self.controller.step(replace(tick, time=ns * 1e-9), slot['wrench'],
                                   slot['joints'])
        if not np.isfinite(out.joint_targets).all():   # never sent: the last command is held
            self._invalid(f'tick {ns * 1e-9:.3f} s gave a non-finite command')
            hold = self._last_command if self._last_command is not None else slot['joints']
            self._publish(ns, msg.header.stamp, hold, None, missing=True)
            return
        self._last_command = out.joint_targets
        self._publish(ns, msg.header.stamp, out.joint_targets, out, missing=False)

    def _check_timeouts(self) -> None:
        for ns, slot in self.ticks.overdue(time.monotonic(), self.input_timeout):
            hold = self._last_command if self._last_command is not None else self._last_joints
            self.missed += 1
            missing = ', '.join(self.ticks.missing(slot))
            self.get_logger().warning(
                f'tick {ns * 1e-9:.3f} s: missing {missing}; holding the last command '
                f'(missed {self.missed})', throttle_duration_sec=2.0)
            if hold is None:
                continue
            stamp = rclpy.time.Time(nanoseconds=ns).to_msg()
            self._publish(ns, stamp, hold, None, missing=True)

    def _publish(self, ns: int, stamp, joints: np.ndarray, out, missing: bool) -> None:
        self.ticks.answer(ns)       # an older tick that never completed is superseded
        cmd = JointState()
        cmd.header.stamp = stamp
        cmd.name = list(self.joints)
        cmd.position = [float(x) for x in joints]
        self.pub_cmd.publish(cmd)
        self.pub_state.publish(leg_state(self.leg, stamp, joints, out, missing))


def main(args=None) -> int:
    return run_node(LegControllerNode, 'leg_controller', args)


if __name__ == '__main__':
    raise SystemExit(main())
