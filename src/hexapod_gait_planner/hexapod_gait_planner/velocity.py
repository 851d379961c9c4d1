"""The walk's velocity command (/cmd_vel) as the planner takes it; no ROS.

A command (vx, vy in m/s, wz in rad/s, in base_link) is refused whole, with the reason, when a
component is not finite, when it asks for more than REFUSE_FACTOR times a speed limit (a
unit slip, a corrupt message: not something to clamp and walk at), or when it is stamped in
another frame than base_link. Otherwise it is clamped to the speed limits, and the walk
follows it within the acceleration limits: at each tick of period dt the velocity moves
towards the command by at most (a_lin dt, a_lin dt, a_ang dt), as nav2's velocity smoother
and twist_mux's users do it. A stale command (no new one for cmd_vel_timeout) is a command
to stop, followed the same way.
"""
from __future__ import annotations

from dataclasses import dataclass
import math
from typing import Tuple

Velocity = Tuple[float, float, float]          # vx, vy (m/s), wz (rad/s)
FRAMES = ('', 'base_link')                     # a TwistStamped's frame_id the walk accepts
REFUSE_FACTOR = 10.0


@dataclass(frozen=True)
class VelocityLimits:
    max_linear: float = 0.1            # m/s, per axis: the longest stroke (0.1 m) per 1 s stance
    max_angular: float = 0.5           # rad/s
    max_linear_accel: float = 0.1      # m/s^2
    max_angular_accel: float = 0.5     # rad/s^2

    def validate(self) -> 'VelocityLimits':
        for name in ('max_linear', 'max_angular', 'max_linear_accel', 'max_angular_accel'):
            v = getattr(self, name)
            if not (math.isfinite(v) and v > 0):
                raise ValueError(f'{name} must be a finite number > 0, got {v!r}')
        return self


def _clamp(x: float, limit: float) -> float:
    return max(-limit, min(limit, x))


class VelocityCommand:
    """The commanded velocity and the one the walk follows (rate-limited towards it)."""

    def __init__(self, limits: VelocityLimits, initial: Velocity = (0.0, 0.0, 0.0)) -> None:
        self.limits = limits.validate()
        self.current: Velocity = tuple(float(v) for v in initial)     # type: ignore
        self.target: Velocity = self.current

    def problem(self, vx: float, vy: float, wz: float, frame: str = '') -> str:
        """Why a command is refused ('' : it is not)."""
        if not all(math.isfinite(v) for v in (vx, vy, wz)):
            return 'not finite'
        lim = self.limits
        if max(abs(vx), abs(vy)) > REFUSE_FACTOR * lim.max_linear or \
                abs(wz) > REFUSE_FACTOR * lim.max_angular:
            return (f'({vx:g}, {vy:g}, {wz:g}) is more than {REFUSE_FACTOR:g} x the limits '
                    f'({lim.max_linear:g} m/s, {lim.max_angular:g} rad/s)')
        if frame not in FRAMES:
            return f'frame {frame!r} is not base_link'
        return ''

    def command(self, vx: float, vy: float, wz: float, frame: str = '') -> Velocity:
        """Take a command (ValueError with the reason when refused); returns the target it
        sets, clamped to the speed limits."""
        why = self.problem(vx, vy, wz, frame)
        if why:
            raise ValueError(why)
        lim = self.limits
        self.target = (_clamp(vx, lim.max_linear), _clamp(vy, lim.max_linear),
                       _clamp(wz, lim.max_angular))
        return self.target

    def stop(self) -> None:
        self.target = (0.0, 0.0, 0.0)

    def hold(self) -> None:
        """Follow no further: the target becomes the velocity followed now."""
        self.target = self.current

    def step(self, dt: float) -> Velocity:
        """The velocity to walk at after dt s: towards the target within the accelerations."""
        lim = self.limits
        steps = (lim.max_linear_accel * dt, lim.max_linear_accel * dt,
                 lim.max_angular_accel * dt)
        self.current = tuple(c + _clamp(t - c, s) for c, t, s in          # type: ignore
                             zip(self.current, self.target, steps))
        return self.current
