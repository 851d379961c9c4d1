"""Foot contact state machine of the reactive behaviour (Sect. 3); no ROS.

In a planned swing, a normal load above force_threshold (1.0 N in the paper) stops the swing
trajectory and switches the leg to stance at the point where it touched ("early touchdown").
So that the load still on the foot at lift-off does not count, a touchdown is only accepted
after the foot has been unloaded (load below the release threshold) once in that swing and at
least `min_swing_progress` into it. The load measured on the first tick of a swing predates
the lift-off command, so it never counts as unloaded. With hysteresis > 0 the release threshold is
force_threshold - hysteresis (else it equals force_threshold).
"""
from __future__ import annotations

from dataclasses import dataclass
import math

from hexapod_description.parameters import FORCE_THRESHOLD
from hexapod_description.robot import STANCE, SWING   # noqa: F401 (re-exported)


@dataclass(frozen=True)
class ContactParams:
    force_threshold: float = FORCE_THRESHOLD.default    # N
    hysteresis: float = 0.0         # N
    min_swing_progress: float = 0.0

    def validate(self) -> 'ContactParams':
        if not (math.isfinite(self.force_threshold) and self.force_threshold > 0):
            raise ValueError('force_threshold must be a finite number > 0')
        if not (math.isfinite(self.hysteresis) and 0 <= self.hysteresis < self.force_threshold):
            raise ValueError('hysteresis must be >= 0 and below force_threshold')
        if not 0 <= self.min_swing_progress < 1:
            raise ValueError('min_swing_progress must be in [0, 1)')
        return self


@dataclass
class ContactEvent:
    phase: int                 # phase to execute this tick
    contact: bool              # foot loaded according to the thresholds
    early_touchdown: bool      # executing stance inside a planned swing
    touchdown_event: bool      # the early touchdown was detected on this tick


class ContactStateMachine:
    """Tracks one leg. update() once per tick with the planned phase and the normal load."""

    def __init__(self, params: ContactParams, adaptive: bool = True) -> None:
        self.params = params.validate()
        self.adaptive = adaptive
        self._phase_index = None
        self._unloaded = False
        self._early = False
        self._contact = False

    def update(self, planned_phase: int, phase_index: int, progress: float,
               normal_force: float) -> ContactEvent:
        p = self.params
        on, off = p.force_threshold, p.force_threshold - p.hysteresis
        # contact flag with hysteresis (no hysteresis: on == off)
        self._contact = normal_force > (off if self._contact else on) if p.hysteresis else \
            normal_force > on
        first_tick = phase_index != self._phase_index
        if first_tick:
            self._phase_index = phase_index
            self._unloaded = False
            self._early = False
        if planned_phase != SWING or not self.adaptive:
            return ContactEvent(planned_phase, self._contact, False, False)
        if self._early:
            return ContactEvent(STANCE, self._contact, True, False)
        if first_tick:
            return ContactEvent(SWING, self._contact, False, False)
        if normal_force < off or (not p.hysteresis and normal_force <= on):
            self._unloaded = True
        if self._unloaded and progress >= p.min_swing_progress and normal_force > on:
            self._early = True
            return ContactEvent(STANCE, True, True, True)
        return ContactEvent(SWING, self._contact, False, False)
