"""The elevator reflex (beyond the paper); no ROS. A small explicit state machine per leg.

Stick insects and hexapod robots modelled on them (Cruse's Walknet; Bjelonic et al.'s Weaver
on its stepping reflexes) answer a swing leg that strikes an obstacle by lifting it higher
and going on, where the paper's controller reads any load above the threshold as a touchdown
and stops the swing against the obstacle's side. A strike is told from a landing by the
direction of the load: in base_link, the force of the ground on the foot F = R_foot f (f the
foot sensor's, kinematics.foot_rotation), a landing pushes the foot up (F_z), an obstacle's
side back against the swing (F_xy). In a planned swing, past STRIKE_WINDOW's start (the
lift-off's own load has gone), a tick with

    |F_xy| > elevator_force   and   |F_xy| > F_z                                (E1)

is a strike: the load of that tick is not a touchdown (nor of any later tick while it holds),
and from the first strike of a swing on, the rest of it is raised by

    dz(s) = elevator_height * smoothstep((s - s_strike) / (1 - s_strike) * RISE)   (E2)

(s the swing's progress, full height within the first 1 / RISE of what is left of it), once
per swing; the next planned phase starts from where the foot is (the leg's offset carries the
lift into the stance and blends it out over the next swing, as any reactive offset).
elevator_height 0 (the default) disables it: the paper's behaviour, Table 1's runs.
"""
from __future__ import annotations

from dataclasses import dataclass
import math
from typing import Optional, Sequence, Tuple

from hexapod_description.robot import SWING

STRIKE_WINDOW = (0.1, 0.9)     # swing progress within which a strike counts
RISE = 3.0                     # the lift is whole within a third of the swing left


def smoothstep(s: float) -> float:
    s = min(max(s, 0.0), 1.0)
    return s * s * (3.0 - 2.0 * s)


@dataclass(frozen=True)
class ElevatorParams:
    height: float = 0.0        # m: how much higher the rest of the swing goes; 0 off
    force: float = 1.5         # N: the horizontal load of a strike (E1)

    def validate(self) -> 'ElevatorParams':
        if not (math.isfinite(self.height) and 0 <= self.height <= 0.2):
            raise ValueError('elevator_height must be in [0, 0.2] m')
        if not (math.isfinite(self.force) and self.force > 0):
            raise ValueError('elevator_force must be a finite number > 0')
        return self


class ElevatorReflex:
    """One leg's reflex: update() once per tick with the planned phase and the load."""

    def __init__(self, params: ElevatorParams) -> None:
        self.params = params.validate()
        self._index: Optional[int] = None
        self._struck_at: Optional[float] = None     # the swing progress of its strike
        self.strikes = 0                            # counted over the run

    @property
    def enabled(self) -> bool:
        return self.params.height > 0

    def update(self, planned_phase: int, phase_index: int, progress: float,
               load_base: Sequence[float]) -> Tuple[float, bool]:
        """(the lift dz of eq. E2 for this tick (m), whether this tick is a strike)."""
        if phase_index != self._index:
            self._index, self._struck_at = phase_index, None
        if planned_phase != SWING:
            return 0.0, False
        fx, fy, fz = (float(v) for v in load_base)
        horizontal = math.hypot(fx, fy)
        strike = (STRIKE_WINDOW[0] <= progress <= STRIKE_WINDOW[1] and
                  horizontal > self.params.force and horizontal > fz)       # (E1)
        if strike and self._struck_at is None:      # the first of this swing lifts it
            self._struck_at = progress
            self.strikes += 1
        if self._struck_at is None:
            return 0.0, False
        left = max(1.0 - self._struck_at, 1e-9)
        return self.params.height * smoothstep((progress - self._struck_at) / left * RISE), \
            strike
