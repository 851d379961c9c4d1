"""Validation of joint position commands before they reach the physics; no ROS, no MuJoCo.

Policy (the robot interface contract, docs/robot_interface.md):
- a message whose names are unknown or repeated, whose position array length differs from
  its name array, whose velocity/effort arrays are neither empty nor of that length, or that
  holds a non-finite position is rejected whole, and counted under its reason;
- a finite position beyond its joint's limits is clamped to the limit and counted as clamped.
"""
from __future__ import annotations

from collections import Counter
from dataclasses import dataclass, field
import math
from typing import Dict, Mapping, Optional, Sequence, Tuple


@dataclass
class FilterResult:
    """Accepted targets by joint name, or the reason the message was rejected."""

    targets: Dict[str, float] = field(default_factory=dict)
    reason: Optional[str] = None
    clamped: Tuple[str, ...] = ()

    @property
    def ok(self) -> bool:
        return self.reason is None


class CommandFilter:
    """Checks JointState-like commands against joint names and limits; counts what it saw."""

    REASONS = ('unknown_joint', 'duplicate_joint', 'length_mismatch', 'non_finite', 'empty')

    def __init__(self, limits: Mapping[str, Tuple[float, float]]) -> None:
        self.limits = dict(limits)
        self.rejected: Counter = Counter()
        self.clamped = 0
        self.accepted = 0

    def check(self, names: Sequence[str], position: Sequence[float],
              velocity: Sequence[float] = (), effort: Sequence[float] = ()) -> FilterResult:
        res = self._check(list(names), list(position), len(velocity), len(effort))
        if res.ok:
            self.accepted += 1
            self.clamped += len(res.clamped)
        else:
            self.rejected[res.reason.split(':')[0]] += 1
        return res

    def _check(self, names, position, n_vel: int, n_eff: int) -> FilterResult:
        if not names:
            return FilterResult(reason='empty: no joint names')
        if len(position) != len(names) or n_vel not in (0, len(names)) or \
                n_eff not in (0, len(names)):
            return FilterResult(reason=f'length_mismatch: {len(names)} names, '
                                f'{len(position)} positions, {n_vel} velocities, '
                                f'{n_eff} efforts')
        unknown = [n for n in names if n not in self.limits]
        if unknown:
            return FilterResult(reason=f'unknown_joint: {", ".join(map(repr, unknown))}')
        if len(set(names)) != len(names):
            return FilterResult(reason='duplicate_joint: a joint is named twice')
        targets, clamped = {}, []
        for n, p in zip(names, position):
            p = float(p)
            if not math.isfinite(p):
                return FilterResult(reason=f'non_finite: {n} = {p}')
            lo, hi = self.limits[n]
            if p < lo or p > hi:
                clamped.append(n)
                p = min(max(p, lo), hi)
            targets[n] = p
        return FilterResult(targets=targets, clamped=tuple(clamped))

    @property
    def rejected_total(self) -> int:
        return sum(self.rejected.values())
