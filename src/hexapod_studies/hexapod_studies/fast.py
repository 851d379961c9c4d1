"""A run stepped in one process without DDS, for studies (issue 23.3): the graph's own cores
in the graph's lockstep order, so that its measures are the graph's, exactly; no rclpy.

Per tick k (stamp k T), as the lockstep graph runs it: the bridge's SimCore snapshot through
its SensorModel (the robot's sensors) and the ground truth of the tick (sim_core.
ground_truth_messages, the torso pose: ros_interface.pose_message); the planner's GaitPlanner
target of every leg as its LegTarget message (messages.leg_target) and back (leg_tick); each
LegController's step on the tick's target, foot force and joints; the 18 commands through the
bridge's CommandFilter into SimCore, one control period stepped. The same objects, values and
conversions as the nodes (float64 all the way: a message carries the same numbers); no
message crosses a process, nothing waits. The graph stays the reference and the default: this
path is tested against it run for run (tests/test_fast_run.py) and is used only when asked
(`hexapod tune --fast`).

Only experiments whose graph takes no other input than the lockstep tick run here: posture
control, the tip-over guard, a lying start, live parameters, a real-time or robot driver are
refused (Unsupported), as is anything the nodes would have refused or held (a non-finite
target or command: Diverged): a result is the graph's or none.
"""
from __future__ import annotations

from dataclasses import replace
from pathlib import Path
import time
from typing import Any, Dict, List, Tuple

from builtin_interfaces.msg import Time
from hexapod_description.kinematics import LegKinematics
from hexapod_description.parameters import defaults, FORCE_THRESHOLD
from hexapod_description.robot import JOINT_NAMES, leg_joint_names, LEGS, load_robot
from hexapod_description.stamps import sec_nanosec, stamp_s
from hexapod_experiment.experiment import Experiment
from hexapod_gait_planner.gait import GaitPlanner
from hexapod_gait_planner.messages import leg_target
from hexapod_gait_planner.parameters import GAIT_PARAMETERS, gait_params
from hexapod_interface.command_filter import CommandFilter
from hexapod_interface.ros_interface import pose_message
from hexapod_leg_controller.leg import LegController
from hexapod_leg_controller.messages import leg_state, leg_tick
from hexapod_leg_controller.parameters import LEG_PARAMETERS, leg_params
from hexapod_sim_bridge.parameters import BRIDGE_PARAMETERS
from hexapod_sim_bridge.realism import Realism, SensorModel
from hexapod_sim_bridge.sim_core import ground_truth_messages, make_sim
import numpy as np


class Unsupported(ValueError):
    """An experiment whose graph has inputs this path does not step."""


class Diverged(RuntimeError):
    """A tick the graph's nodes would have refused or held: the graph is the only answer."""


def check_supported(exp: Experiment) -> None:
    """Unsupported naming what, for an experiment this path cannot step as its graph does."""
    why = [what for what, yes in (
        ('posture control or the tip-over guard', exp.body_inputs),
        ('a lying start', exp.start_pose != 'standing'),
        ('live parameters', exp.live_parameters),
        (f'the {exp.driver} driver', exp.driver != 'sim'),
        (f'{exp.mode} mode', exp.mode != 'lockstep')) if yes]
    if why:
        raise Unsupported(f'{exp.name}: not steppable in one process: {", ".join(why)}')


def _stamp(ns: int) -> Time:
    sec, nanosec = sec_nanosec(ns)
    return Time(sec=sec, nanosec=nanosec)


class FastRun:
    """One experiment, stepped tick by tick as its lockstep graph would (see the module)."""

    def __init__(self, exp: Experiment) -> None:
        check_supported(exp)
        self.exp = exp
        bridge = {**defaults(BRIDGE_PARAMETERS), **exp.bridge}
        robot_file = exp.bridge.get('robot_file') or None
        realism = Realism(**exp.realism_values())
        self.sim = make_sim(exp.scene_spec(), 1.0 / exp.control_rate,
                            bridge['command_interpolation'], exp.physics_dt, robot_file,
                            'standing', realism)
        self.sim.force_threshold = exp.legs.get('force_threshold', FORCE_THRESHOLD.default)
        self.sensors = SensorModel(realism, exp.seed,
                                   self.sim.servo.resolution if self.sim.servo else 0.0)
        self.filter = CommandFilter(self.sim.limits)
        self.period_ns = int(round(1e9 / exp.control_rate))
        robot = load_robot(robot_file)
        self.planner = GaitPlanner(gait_params({**defaults(GAIT_PARAMETERS), **exp.gait}),
                                   {leg: robot.standing_foot(leg) for leg in LEGS})
        dt = 1.0 / exp.control_rate
        params = leg_params({**defaults(LEG_PARAMETERS), **exp.legs}, dt)
        self.legs = {leg: LegController(LegKinematics(robot, leg), params, dt) for leg in LEGS}
        self.joints = {leg: leg_joint_names(leg) for leg in LEGS}
        self.index = {leg: [JOINT_NAMES.index(j) for j in self.joints[leg]] for leg in LEGS}

    def run(self) -> Tuple[Dict[str, List[Tuple[int, Any]]], Dict[str, Any]]:
        """The run: its measured topics' messages (topic -> [(stamp ns, message)]) and the
        bridge's counts (ticks, physics_resets, clamped commands)."""
        from .report import MEASURED_TOPICS    # (no planner status: none of its inputs)
        data: Dict[str, List[Tuple[int, Any]]] = {t: [] for t in MEASURED_TOPICS
                                                  if t != '/diagnostics'}
        tick, end = 0, self.exp.duration * 1e9
        counts = dict(ticks=0, physics_resets=0, clamped_commands=0)
        while True:
            ns = tick * self.period_ns
            stamp = _stamp(ns)
            s = self.sensors.apply(self.sim.snapshot())        # the bridge's tick
            data['/body/pose'].append((ns, pose_message(stamp, s.base_position, s.base_quat)))
            for topic, msg in zip(('/sim/feet', '/sim/foot_loads', '/sim/joint_work'),
                                  ground_truth_messages(stamp, s, self.sim)):
                data[topic].append((ns, msg))
            t = stamp_s(stamp)              # the planner's tick
            pending: Dict[str, float] = {}
            for k, leg in enumerate(LEGS):  # each leg's tick
                tick_in = leg_tick(leg_target(leg, stamp, self.planner.target(leg, t)))
                force, joints = s.foot_force[k], s.position[self.index[leg]]
                c = self.legs[leg]
                problem = c.input_problem(tick=tick_in, force=force, joints=joints)
                if problem:
                    raise Diverged(f'{leg} at {t:.3f} s: {problem}')
                out = c.step(replace(tick_in, time=ns * 1e-9), force, joints)
                if not np.isfinite(out.joint_targets).all():
                    raise Diverged(f'{leg} at {t:.3f} s: a non-finite command')
                data[f'/legs/{leg}/state'].append(
                    (ns, leg_state(leg, stamp, out.joint_targets, out, False)))
                res = self.filter.check(list(self.joints[leg]),
                                        [float(x) for x in out.joint_targets], [], [])
                if not res.ok:
                    raise Diverged(f'{leg} at {t:.3f} s: command refused: {res.reason}')
                counts['clamped_commands'] += bool(res.clamped)
                pending.update(res.targets)
            if ns >= end:
                break                       # the last tick is answered, nothing advanced
            self.sim.set_targets(pending)   # the bridge's advance
            if not self.sim.advance():
                counts['physics_resets'] += 1
            tick += 1
            counts['ticks'] += 1
        return data, counts


def fast_row(run: Any, bag: Path, composed: bool = True, progress: bool = False
             ) -> Dict[str, Any]:
    """A campaign's result row of `run` (campaign.PlannedRun), stepped here: its measures as
    load_run gives them from a bag (report.run_from_messages); `bag` is not written (there is
    none), `composed` and `progress` are the graph's and ignored. Not ok when the bridge
    would have counted a physics reset (the outcome check fails such a run)."""
    from .campaign import result_row
    from .report import run_from_messages
    exp = run.experiment
    t0 = time.monotonic()
    data, counts = FastRun(exp).run()
    wall = time.monotonic() - t0
    ok = counts['physics_resets'] == 0
    message = (f'{exp.name}: {exp.duration:g} s sim in {wall:.1f} s wall, in one process'
               if ok else f'{exp.name}: not the configured run: {counts["physics_resets"]} '
               'physics resets (the simulation diverged)')
    metrics = run_from_messages(Path(bag), exp.to_dict(), data).metrics.as_dict()
    return result_row(run, ok, message, '' if ok else 'outcome', '', metrics)
