"""Tip-over guard (beyond the paper); no ROS.

From the IMU alone: the torso's tilt, the angle between its z axis and the vertical,

    tilt = acos(1 - 2 (q_x^2 + q_y^2))                                           (G1)

for the unit quaternion (w, x, y, z) world <- base_link, and its tilt rate, the horizontal
part of the angular velocity in base_link, |(w_x, w_y)|. Beyond max_tilt or max_tilt_rate
the guard trips, once, and stays tripped: the planner stops the walk, puts every foot down,
lowers the torso, and reports the angles (ERROR on /diagnostics). A tilt rate is read only
from a standing torso onward (the first max_tilt_rate crossing of a run in which the torso
has never been under it does not count: the drop onto the feet at the start).
"""
from __future__ import annotations

from dataclasses import dataclass
import math
from typing import Optional, Sequence

from hexapod_description.parameters import check_bounds
from hexapod_description.robot_state import tilt

from .posture import roll_pitch


@dataclass(frozen=True)
class GuardParams:
    max_tilt: float = math.radians(30.0)        # rad, a tilt excursion in falls.py
    max_tilt_rate: float = 3.0                  # rad/s

    def validate(self) -> 'GuardParams':
        return check_bounds(self, GUARD_BOUNDS)


GUARD_BOUNDS = dict(max_tilt=(0.01, math.pi / 2), max_tilt_rate=(0.1, 100.0))


@dataclass(frozen=True)
class Trip:
    """Why and when the guard tripped: sim time (s), roll, pitch, tilt (rad), tilt rate
    (rad/s)."""

    time: float
    roll: float
    pitch: float
    tilt: float
    tilt_rate: float
    reason: str

    def describe(self) -> str:
        return (f'{self.reason} at {self.time:.2f} s: roll {math.degrees(self.roll):.1f} deg, '
                f'pitch {math.degrees(self.pitch):.1f} deg, tilt '
                f'{math.degrees(self.tilt):.1f} deg, tilt rate '
                f'{math.degrees(self.tilt_rate):.0f} deg/s')


def tilt_of(quat_wxyz: Sequence[float]) -> float:
    """(G1)."""
    return float(tilt(quat_wxyz))


class TipOverGuard:

    def __init__(self, params: GuardParams = GuardParams()) -> None:
        self.params = params.validate()
        self.trip: Optional[Trip] = None
        self._settled = False      # the tilt rate has been under its limit once

    def update(self, time: float, quat_wxyz: Sequence[float],
               gyro: Sequence[float]) -> Optional[Trip]:
        """The trip, from the tick it happens on (None while it has not)."""
        if self.trip is not None:
            return self.trip
        tilt = tilt_of(quat_wxyz)
        rate = math.hypot(float(gyro[0]), float(gyro[1]))
        p = self.params
        reason = ''
        if tilt > p.max_tilt:
            reason = f'tilt beyond {math.degrees(p.max_tilt):.0f} deg'
        elif rate > p.max_tilt_rate and self._settled:
            reason = f'tilt rate beyond {math.degrees(p.max_tilt_rate):.0f} deg/s'
        self._settled = self._settled or rate <= p.max_tilt_rate
        if reason:
            roll, pitch = roll_pitch(quat_wxyz)
            self.trip = Trip(time, roll, pitch, tilt, rate, reason)
        return self.trip
