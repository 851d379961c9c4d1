"""The leg controller node's core: everything one leg decides, one tick at a time; no ROS.

The leg node (leg_node.py), the composed graph and the in-process path of studies
(hexapod_studies.fast) all call this object alike: the node only declares the parameters,
converts messages, assembles a tick's three inputs (hexapod_interface.tick_inputs) and calls
it. Each input is checked as it arrives (`target_problem`, `force_problem`, `joints_problem`:
outside its physical range, leg.InputLimits, it is refused and counted, and its tick is never
complete). A complete tick is answered by the controller (leg.LegController.step: contact,
impedance, IK); a non-finite answer is never sent, the last command is held instead. A tick
still incomplete when its wait ends is answered with a hold (`hold`). Parameter changes
(`configure`) take effect from the next tick on a fresh controller state.
"""
from __future__ import annotations

from dataclasses import dataclass
import math
from typing import Any, Mapping, Optional

from hexapod_description.kinematics import LegKinematics
from hexapod_description.parameters import CONTROL_RATE, defaults
from hexapod_description.robot import check_leg, leg_joint_names, RobotParams
import numpy as np

from .leg import LegController, LegOutput, LegTick
from .parameters import DYNAMIC, LEG_PARAMETERS, leg_params


@dataclass
class LegAnswer:
    """What a tick sends: the three joint targets, what the controller did (None for a
    hold) and whether the tick was answered with a hold (inputs_missing)."""

    joint_targets: np.ndarray
    output: Optional[LegOutput]
    missing: bool


class LegCore:

    def __init__(self, robot: RobotParams, leg: str, values: Mapping[str, Any]) -> None:
        """Leg `leg` of `robot` with parameter values (LEG_PARAMETERS and control_rate,
        missing ones at their defaults); ValueError naming the parameter when refused."""
        self.leg = check_leg(leg)
        self.values = {**defaults(LEG_PARAMETERS), **{k: v for k, v in values.items()
                                                      if k in defaults(LEG_PARAMETERS)}}
        self.rate = float(values.get('control_rate', CONTROL_RATE.default))
        self.dt = 1.0 / self.rate
        self.kin = LegKinematics(robot, self.leg)
        self.joints = leg_joint_names(self.leg)
        self.controller = LegController(self.kin, leg_params(self.values, self.dt), self.dt)
        self.counts = dict(missed=0, invalid=0)
        self.last_command: Optional[np.ndarray] = None
        self.last_joints: Optional[np.ndarray] = None

    def configure(self, values: Mapping[str, Any]) -> None:
        """Dynamic parameters changed (DYNAMIC): from the next tick, on a fresh controller
        state; ValueError (nothing changed) when the new set is refused."""
        changed = {k: v for k, v in values.items() if k in DYNAMIC}
        if not changed:
            return
        merged = {**self.values, **changed}
        controller = LegController(self.kin, leg_params(merged, self.dt), self.dt)
        self.values, self.controller = merged, controller

    # ------------------------------------------------------------------------ inputs
    def refused(self, problem: str) -> str:
        """`problem`, counted as an invalid input when there is one."""
        if problem:
            self.counts['invalid'] += 1
        return problem

    def target_problem(self, leg: str, tick: LegTick) -> str:
        """Why a target is refused ('' : taken)."""
        return self.refused(f'target for {leg!r}' if leg != self.leg
                            else self.controller.input_problem(tick=tick))

    def force_problem(self, force: np.ndarray) -> str:
        return self.refused(self.controller.input_problem(force=force))

    def joints_problem(self, joints: Optional[np.ndarray]) -> str:
        """Why a joint reading (this leg's three, None when /joint_states lacks them) is
        refused; a taken one is the last known joints."""
        if joints is None:
            return self.refused(f'/joint_states without {", ".join(self.joints)}')
        problem = self.controller.input_problem(joints=joints)
        if problem:
            return self.refused(f'/joint_states: {problem}')
        self.last_joints = joints
        return ''

    # ------------------------------------------------------------------------ answers
    def tick(self, ns: int, tick: LegTick, force: np.ndarray, joints: np.ndarray
             ) -> LegAnswer:
        """The answer of the complete tick stamped `ns` (each input taken by its *_problem)."""
        out = self.controller.step(LegTick(ns * 1e-9, tick.phase, tick.progress, tick.index,
                                           tick.position, tick.stance_velocity),
                                   force, joints, checked=True)
        if not all(map(math.isfinite, out.joint_targets.tolist())):   # never sent: held
            self.counts['invalid'] += 1
            hold = self.last_command if self.last_command is not None else joints
            return LegAnswer(hold, None, True)
        self.last_command = out.joint_targets
        return LegAnswer(out.joint_targets, out, False)

    def hold(self) -> Optional[LegAnswer]:
        """The answer of a tick whose inputs never all came (counted): the last command, or
        the last joints; None before either exists."""
        self.counts['missed'] += 1
        hold = self.last_command if self.last_command is not None else self.last_joints
        return None if hold is None else LegAnswer(hold, None, True)

    def describe(self) -> str:
        v = self.values
        return (f'leg {self.leg}: adaptive {v["adaptive"]}, omega_n {v["omega_n"]:g}, zeta '
                f'{v["zeta"]:g}, threshold {v["force_threshold"]:g} N, {self.rate:g} Hz')
