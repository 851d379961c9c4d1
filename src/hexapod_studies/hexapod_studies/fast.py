"""A run stepped in one process without DDS, for studies: the graph's own cores in the graph's
lockstep order, so that its measures are the graph's, exactly; no rclpy.

Each node of the lockstep graph decides what it does in a core that its node only wires
(hexapod_sim_bridge.core.BridgeCore, hexapod_gait_planner.core.PlannerCore,
hexapod_leg_controller.core.LegCore); this module builds the same cores from the same
parameters (hexapod_bringup.graph.graph_parameters) and calls them in the order the lockstep
graph does, per tick k (stamp k T): the bridge's sensors of the tick (and its ground truth);
the estimator's odometry of the tick (hexapod_state_estimation); the planner's tick on the
joints, foot loads and IMU it would have received (the body behaviours, a lying start and its
stand-up included); each leg's tick on its target (the
numbers of its LegTarget message, as the leg receives them), foot force and joints; the 18
commands into the bridge, which advances one control period. Float64 all the way, as the
messages carry them: the same numbers. The graph stays the reference and the default: this
path is tested against it run for run (tests/test_fast_run.py) and is used only when asked
(`hexapod tune --fast`, `hexapod campaign --fast`).

What has no other input than the lockstep tick runs here. Live parameters (changes from the
domain), real time and a robot driver are refused (Unsupported), as is anything the nodes
would have refused or timed out on (an input outside its range, a refused command: Diverged):
a result is the graph's or none.
"""
from __future__ import annotations

from pathlib import Path
import time
from typing import Any, Callable, Dict, List, Sequence, Tuple

from builtin_interfaces.msg import Time
from hexapod_bringup.graph import graph_parameters
from hexapod_navigation.follower import GoalFollower, odometry_pose
from hexapod_navigation.parameters import FOLLOWER_PARAMETERS, follower_params
from hexapod_navigation.route import parse_route_text, RouteRunner
from hexapod_description.robot import JOINT_NAMES, leg_joint_names, LEGS, load_robot
from hexapod_description.stamps import sec_nanosec, stamp_s
from hexapod_experiment.experiment import Experiment
from hexapod_gait_planner.core import BodyReading, PlannerCore
from hexapod_gait_planner.gait import FootTarget
from hexapod_gait_planner.messages import status_message
from hexapod_interface.ros_interface import pose_message
from hexapod_interface.topics import BODY_POSE, DIAGNOSTICS, leg_state_topic, ODOM, SIM_FEET
from hexapod_interface.topics import SIM_FOOT_LOADS, SIM_JOINT_WORK
from hexapod_leg_controller.core import LegCore
from hexapod_leg_controller.leg import LegTick
from hexapod_leg_controller.messages import leg_state
from hexapod_sim_bridge.core import BridgeCore
from hexapod_sim_bridge.sim_core import ground_truth_messages
from hexapod_state_estimation.estimator import ImuReading, StateEstimator
from hexapod_state_estimation.messages import odometry_message
import numpy as np

Call = Callable[[PlannerCore], Any]     # a command or service call to the planner


class Unsupported(ValueError):
    """An experiment whose graph has inputs this path does not step."""


class Diverged(RuntimeError):
    """A tick the graph's nodes would have refused or held: the graph is the only answer."""


def check_supported(exp: Experiment) -> None:
    """Unsupported naming what, for an experiment this path cannot step as its graph does."""
    why = [what for what, yes in (
        ('live parameters', exp.live_parameters),
        (f'the {exp.driver} driver', not exp.simulated),
        (f'{exp.mode} mode', exp.simulated and not exp.lockstep_sim)) if yes]
    if why:
        raise Unsupported(f'{exp.name}: not steppable in one process: {", ".join(why)}')


def _leg_tick(target: FootTarget) -> LegTick:
    """The leg's tick from the planner's target: the numbers its LegTarget message carries
    (messages.leg_target, then leg_tick, without building the message)."""
    return LegTick(0.0, target.phase, float(target.progress), int(target.index),
                   np.array(target.position, dtype=float),
                   np.array(target.stance_velocity, dtype=float))


def _stamp(ns: int) -> Time:
    sec, nanosec = sec_nanosec(ns)
    return Time(sec=sec, nanosec=nanosec)


class FastRun:
    """One experiment, stepped tick by tick as its lockstep graph would (see the module)."""

    def __init__(self, exp: Experiment, every_state: bool = True) -> None:
        """every_state: each leg's state of every tick, as the bag has them; false: only
        those of a touchdown, all the measures read (report.run_from_messages)."""
        check_supported(exp)
        self.exp, self.every_state = exp, every_state
        nodes = {name: params for name, (_, params) in graph_parameters(exp).items()}
        robot = load_robot(None)
        self.bridge = BridgeCore(nodes['sim_bridge'])
        self.planner = PlannerCore(robot, nodes['gait_planner'])
        self.legs = {leg: LegCore(robot, leg, nodes[f'leg_{leg}']) for leg in LEGS}
        self.estimator = StateEstimator(robot, nodes['state_estimator'])
        self.route = _route_runner(nodes['goal_follower']) if exp.route else None
        self._command: Any = None           # the follower's answer to this tick's /odom
        self.joints = {leg: list(leg_joint_names(leg)) for leg in LEGS}
        self.index = {leg: [JOINT_NAMES.index(j) for j in self.joints[leg]] for leg in LEGS}
        self.wrenches = [leg in self.planner.body_keys for leg in LEGS]
        # per leg, in LEGS order: its name, core, joint names and state topic
        self._legs = [(leg, self.legs[leg], self.joints[leg], leg_state_topic(leg))
                      for leg in LEGS]
        self.answers: List[Any] = []        # what run()'s calls returned

    def run(self, calls: Sequence[Tuple[float, Call]] = ()
            ) -> Tuple[Dict[str, List[Tuple[int, Any]]], Dict[str, Any]]:
        """The run: its measured topics' messages (topic -> [(stamp ns, message)]) and the
        bridge's counts (ticks, physics_resets, clamped commands). `calls`: (sim time, a
        function of the planner's core), each called once before the first tick at or after
        its time, as a service call or a command between two ticks of the graph would be;
        what each returned is in self.answers, in order."""
        from .report import MEASURED_TOPICS
        data: Dict[str, List[Tuple[int, Any]]] = {t: [] for t in MEASURED_TOPICS}
        bridge = self.bridge
        due = sorted(calls, key=lambda c: c[0])
        while True:
            ns = bridge.stamp_ns
            while due and due[0][0] * 1e9 <= ns + 1:
                self.answers.append(due.pop(0)[1](self.planner))
            self._tick(ns, _stamp(ns), data)
            if bridge.done():
                break                       # the last tick is answered, nothing advanced
            bridge.advance()
        counts = dict(ticks=bridge.stats['ticks'], physics_resets=bridge.sim.physics_resets,
                      clamped_joints=bridge.filter.clamped)
        return data, counts

    def _tick(self, ns: int, stamp: Time, data: Dict[str, List[Tuple[int, Any]]]) -> None:
        """Tick ns: the bridge's sensors, the planner's targets, each leg's commands."""
        s = self.bridge.sense()
        data[BODY_POSE].append((ns, pose_message(stamp, s.base_position, s.base_quat)))
        estimate = self.estimator.tick(ns, s.position, s.foot_force[:, 2],
                                       ImuReading(s.imu_gyro, s.imu_accel, s.imu_quat))
        odom = odometry_message(stamp, estimate)
        data[ODOM].append((ns, odom))
        if self.route is not None:
            self._follow(stamp_s(stamp), odom)
        for topic, msg in zip((SIM_FEET, SIM_FOOT_LOADS, SIM_JOINT_WORK),
                              ground_truth_messages(stamp, s, self.bridge.sim)):
            data[topic].append((ns, msg))
        joints = {leg: s.position[self.index[leg]] for leg in LEGS}
        body = None if self.planner.body is None else BodyReading(
            [float(f[2]) if w else 0.0 for f, w in zip(s.foot_force, self.wrenches)],
            tuple(float(x) for x in s.imu_quat), tuple(float(x) for x in s.imu_gyro))
        t = stamp_s(stamp)                  # the planner's time, as its node has it
        out = self.planner.tick(t, joints, body)
        if self._command is not None:       # reaches the planner before its next tick
            why = self.planner.command_velocity(self._command.vx, 0.0, self._command.wz,
                                                'base_link', '')
            if why:
                raise Diverged(f'at {t:.3f} s: the goal follower\'s /cmd_vel: {why}')
        for status in out.statuses:
            data[DIAGNOSTICS].append((ns, status_message(stamp, status)))
        bridge, command_filter = self.bridge, self.bridge.filter
        for (leg, core, names, topic), force in zip(self._legs, s.foot_force):
            tick = _leg_tick(out.targets[leg])
            problem = core.target_problem(leg, tick) or core.force_problem(force) \
                or core.joints_problem(joints[leg])
            if problem:
                raise Diverged(f'{leg} at {t:.3f} s: {problem}')
            answer = core.tick(ns, tick, force, joints[leg])
            if self.every_state or answer.output is not None and answer.output.touchdown_event:
                data[topic].append((ns, leg_state(leg, stamp, answer.joint_targets,
                                                  answer.output, answer.missing)))
            accepted = command_filter.accepted
            bridge.command(names, answer.joint_targets.tolist(), stamp_ns=ns)
            if command_filter.accepted == accepted:     # (the filter refused it)
                raise Diverged(f'{leg} at {t:.3f} s: its command was refused')

    def _follow(self, t: float, odom: Any) -> None:
        """The goal follower's step on this tick's /odom (its node answers every /odom on
        /cmd_vel); the waypoints that ended on it in self.route.results."""
        p, o = odom.pose.pose.position, odom.pose.pose.orientation
        pose, why = odometry_pose(odom.header.frame_id, odom.child_frame_id, p.x, p.y,
                                  (o.w, o.x, o.y, o.z))
        if pose is None:
            raise Diverged(f'at {t:.3f} s: /odom unusable: {why}')
        self._command, _ = self.route.step(t, pose)


def _route_runner(params: Dict[str, Any]) -> RouteRunner:
    """The goal follower's route, as its node builds it from its parameters."""
    names = {p.name for p in FOLLOWER_PARAMETERS}
    follower = GoalFollower(follower_params({k: v for k, v in params.items() if k in names}))
    return RouteRunner(follower, parse_route_text(params['route'],
                                                  follower.params.max_goal_distance),
                       float(params.get('route_start_time', 0.0)))


def measure(exp: Experiment, bag: Path) -> Tuple[bool, str, Dict[str, Any]]:
    """The run of `exp` stepped here, measured as load_run measures a bag
    (report.run_from_messages; `bag` names it, nothing is written): whether it was the
    configured run (not when the bridge counted a physics reset: the outcome check fails such
    a run), what happened, and its measures."""
    from .report import run_from_messages
    t0 = time.monotonic()
    data, counts = FastRun(exp, every_state=False).run()
    wall = time.monotonic() - t0
    ok = counts['physics_resets'] == 0
    message = (f'{exp.name}: {exp.duration:g} s sim in {wall:.1f} s wall, in one process'
               if ok else f'{exp.name}: not the configured run: {counts["physics_resets"]} '
               'physics resets (the simulation diverged)')
    return ok, message, run_from_messages(Path(bag), exp.to_dict(), data).metrics.as_dict()
