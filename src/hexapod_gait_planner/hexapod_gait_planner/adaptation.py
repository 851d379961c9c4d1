"""Stride adaptation online (beyond the paper): the swing's height and the torso's height
from the relief the feet have felt, after Bjelonic et al. 2016 (Weaver: "Reactive motion
generation on a hexapod", which raises its step height and body height over the roughness its
footholds measured); no ROS.

Felt relief. A swing ends on its planned foothold f_i (the walk plane's height at its x, y:
posture.py), unless the early touchdown stops the foot above it (an obstacle, a step up) or
the ground search takes it below (a pit). At the first tick of leg i's stance, its foot
p_i = FK(q_i) in base_link says how far the ground was from where it was expected:

    d_i = |p_i,z - f_i,z|                                                        (A1)

The relief remembered is the largest recent one, forgotten with the time constant tau
(relief_memory), less a dead band d_0 that a flat floor's millimetres stay under:

    rho <- max(rho e^(-dt / tau), d_i)  at each touchdown, rho e^(-dt / tau) between   (A2)
    r = max(rho - d_0, 0)

Stride. Each new swing lifts k_s r higher (at most max_step_rise; a swing in progress keeps
the height it started with), and the torso's height reference rises by k_b r (at most
max_body_rise, within the pose bounds with a commanded height; posture control's rate limit
makes it a ramp):

    h_swing = h_step + min(k_s r, max_step_rise)                                 (A3)
    dz_body = min(k_b r, max_body_rise)                                          (A4)

So a robot that has stepped onto an obstacle as tall as its swing, or struck one with the
elevator reflex and climbed it, walks on with its feet and torso higher, and back down over
tau s of even ground. Off by default (the paper's controller, Table 1); needs posture control
(the walk plane and the height loop).
"""
from __future__ import annotations

from dataclasses import dataclass
import math
from typing import Dict, Mapping, Optional, Sequence

from hexapod_description.parameters import check_bounds
from hexapod_description.robot import LEGS
import numpy as np


@dataclass(frozen=True)
class AdaptationParams:
    """(A1)-(A4): tau (s), d_0 (m), k_s and k_b (m/m) and the rises' bounds (m)."""

    relief_memory: float = 10.0
    relief_deadband: float = 0.01
    step_height_gain: float = 0.5
    max_step_rise: float = 0.03
    body_rise_gain: float = 0.5
    max_body_rise: float = 0.03

    def validate(self) -> 'AdaptationParams':
        return check_bounds(self, BOUNDS)


BOUNDS = dict(relief_memory=(0.1, 1000.0), relief_deadband=(0.0, 0.2),
              step_height_gain=(0.0, 5.0), max_step_rise=(0.0, 0.08),
              body_rise_gain=(0.0, 5.0), max_body_rise=(0.0, 0.03))


class StrideAdaptation:
    """(A1)-(A4), one tick at a time."""

    def __init__(self, params: AdaptationParams) -> None:
        self.params = params.validate()
        self.relief = 0.0                   # rho of (A2), m
        self.touchdowns = 0                 # stances begun, each an (A1) reading
        self._holds: Dict[str, Optional[np.ndarray]] = {leg: None for leg in LEGS}

    def update(self, dt: float, feet: np.ndarray,
               footholds: Mapping[str, Optional[Sequence[float]]]) -> None:
        """A tick: dt s since the last, the feet (6, 3; LEGS order) in base_link, and each
        leg's foothold (base_link) if its last target was a swing, None if a stance: a leg
        whose swing ended since the last tick reads (A1) against the foothold it swung to."""
        p = self.params
        if not (math.isfinite(dt) and dt >= 0.0):
            raise ValueError(f'dt {dt!r} is not a finite non-negative time')
        self.relief *= math.exp(-dt / p.relief_memory)                          # (A2)
        for k, leg in enumerate(LEGS):
            hold, swung = footholds.get(leg), self._holds[leg]
            if hold is None and swung is not None:
                d = abs(float(feet[k][2]) - float(swung[2]))                    # (A1)
                if math.isfinite(d):
                    self.relief = max(self.relief, d)
                    self.touchdowns += 1
            self._holds[leg] = None if hold is None else np.array(hold, float)

    def forget(self) -> None:
        """The swings followed so far end unread (the gait restarted, a tick without inputs)."""
        self._holds = {leg: None for leg in LEGS}

    @property
    def excess(self) -> float:
        """r of (A2): the relief beyond the dead band (m)."""
        return max(self.relief - self.params.relief_deadband, 0.0)

    @property
    def step_rise(self) -> float:
        """(A3): what a new swing lifts on top of the gait's step height (m)."""
        return min(self.params.step_height_gain * self.excess, self.params.max_step_rise)

    @property
    def body_rise(self) -> float:
        """(A4): the rise of the torso's height reference (m)."""
        return min(self.params.body_rise_gain * self.excess, self.params.max_body_rise)
