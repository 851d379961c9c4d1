"""A route: waypoints (x, y[, yaw] in odom) walked in order by the goal follower, for
reproducible runs (an experiment's `route:` key); no ROS.

Each waypoint is a goal of the follower (follower.GoalFollower) with its default tolerances.
The next starts on the sample after the previous one ended, whether it was reached or not
(a waypoint the robot gave up on, no progress, still leaves the rest to walk), so that the
outcome says per waypoint: reached or not, why, when, and what was left. A goal from
elsewhere (the action, /goal_pose) preempts the route: its waypoint ends PREEMPTED and the
ones after it are not walked.

A route as a node parameter is text (ROS parameters have no lists of lists):
`"0.5 0; 0.5 0.5 1.5708; 0 0.5"`, waypoints separated by `;`, numbers by spaces.
"""
from __future__ import annotations

from dataclasses import dataclass
import json
import math
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple

from .follower import Code, Command, Goal, GoalFollower, Outcome, Pose2D

MAX_WAYPOINTS = 1000
ROUTE = 'route'                 # the follower's tag of a route's goals: (ROUTE, index)
FOLLOWER_STATUS = 'goal_follower'   # its /diagnostics status, whose value `route` is the record


@dataclass(frozen=True)
class Waypoint:
    x: float
    y: float
    yaw: Optional[float] = None       # None: any final heading

    def as_list(self) -> List[float]:
        return [self.x, self.y] + ([] if self.yaw is None else [self.yaw])


def parse_route(value: Any, max_leg: float = math.inf) -> Tuple[Waypoint, ...]:
    """Waypoints from a list of [x, y] or [x, y, yaw] (m, rad, in odom); ValueError naming
    the key (route, or the waypoint route[k]) that is malformed, or farther than `max_leg`
    from the one before (the first: from the odom origin, where the robot starts)."""
    if not isinstance(value, (list, tuple)) or not value:
        raise ValueError('route: must be a non-empty list of waypoints [x, y] or [x, y, yaw]')
    if len(value) > MAX_WAYPOINTS:
        raise ValueError(f'route: {len(value)} waypoints, at most {MAX_WAYPOINTS}')
    out: List[Waypoint] = []
    before = (0.0, 0.0)
    for k, w in enumerate(value):
        if not isinstance(w, (list, tuple)) or len(w) not in (2, 3) or not all(
                isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)
                for v in w):
            raise ValueError(f'route[{k}]: {w!r} is not [x, y] or [x, y, yaw] of finite '
                             'numbers')
        leg = math.hypot(w[0] - before[0], w[1] - before[1])
        if leg > max_leg:
            raise ValueError(f'route[{k}]: {leg:.3f} m from the '
                             f'{"waypoint before" if k else "start"}'
                             f', beyond max_goal_distance {max_leg:g} m')
        out.append(Waypoint(float(w[0]), float(w[1]), float(w[2]) if len(w) == 3 else None))
        before = (w[0], w[1])
    return tuple(out)


def route_text(route: Sequence[Waypoint]) -> str:
    """A route as the node's `route` parameter ('' : none)."""
    return '; '.join(' '.join(repr(v) for v in w.as_list()) for w in route)


def parse_route_text(text: str, max_leg: float = math.inf) -> Tuple[Waypoint, ...]:
    """The node's `route` parameter ('' : no route); ValueError naming the waypoint."""
    if not text.strip():
        return ()
    rows = []
    for k, part in enumerate(text.split(';')):
        try:
            rows.append([float(v) for v in part.split()])
        except ValueError:
            raise ValueError(f'route[{k}]: {part.strip()!r} is not numbers') from None
    return parse_route(rows, max_leg)


@dataclass(frozen=True)
class WaypointResult:
    index: int
    waypoint: Waypoint
    outcome: Outcome

    def as_dict(self) -> Dict[str, Any]:
        """The record of a waypoint's end (route_record), numbers rounded to 0.1 mm / ms /
        0.1 mrad; NaN (not walked) as None. distance and heading: what was left of it by the
        odometry when it ended (the arrival error the estimate believed)."""
        o = self.outcome

        def num(v: float, digits: int) -> Optional[float]:
            return round(v, digits) if math.isfinite(v) else None
        return dict(index=self.index, waypoint=self.waypoint.as_list(), reached=o.reached,
                    code=o.code.name, t=num(o.t, 3), elapsed=num(o.elapsed, 3),
                    distance=num(o.distance, 4), heading=num(o.heading, 4),
                    message=o.message)

    def summary(self) -> str:
        o = self.outcome
        return (f'{"reached" if o.reached else "not reached"} at {o.t:.2f} s after '
                f'{o.elapsed:.2f} s, {o.distance:.3f} m left ({o.code.name}: {o.message})')


class RouteRunner:
    """Walks `waypoints` with `follower` from the first sample at or after `start_time`.
    step() once per odometry sample in place of the follower's."""

    def __init__(self, follower: GoalFollower, waypoints: Sequence[Waypoint],
                 start_time: float = 0.0) -> None:
        self.follower = follower
        self.waypoints = tuple(waypoints)
        self.start_time = start_time
        self.results: List[WaypointResult] = []
        self._next = 0                          # the next waypoint to start
        self._current: Optional[int] = None     # the one the follower walks
        self.ended = not self.waypoints

    def step(self, t: float, pose: Pose2D) -> Tuple[Command, List[WaypointResult]]:
        """The follower's command of this sample and the waypoints that ended on it."""
        new: List[WaypointResult] = []
        if not self.ended and self._current is None and t >= self.start_time:
            new += self._start_next(t, pose)
        command = self.follower.step(t, pose)
        if self._current is not None and command.outcome is not None:
            new.append(self._record(self._current, command.outcome))
            self._current = None
            self.ended = self._next >= len(self.waypoints)
        return command, new

    def _start_next(self, t: float, pose: Pose2D) -> List[WaypointResult]:
        """Start the next waypoint the follower takes; those it refuses end at once."""
        new = []
        while self._next < len(self.waypoints):
            k = self._next
            w = self.waypoints[k]
            self._next += 1
            goal = Goal(w.x, w.y, w.yaw)
            refused = self.follower.refusal(goal, pose)
            if refused is None:
                self.follower.start(goal, t, (ROUTE, k))
                self._current = k
                return new
            new.append(self._record(k, Outcome(False, refused.code, refused.message,
                                               math.nan, math.nan, 0.0, t)))
        self.ended = True
        return new

    def _record(self, k: int, outcome: Outcome) -> WaypointResult:
        result = WaypointResult(k, self.waypoints[k], outcome)
        self.results.append(result)
        return result

    def preempted(self, outcome: Outcome) -> List[WaypointResult]:
        """A goal from elsewhere preempted the route's waypoint (`outcome`, as the follower's
        start() returned it): that one and every one after it end unreached."""
        if self.ended:
            return []
        new = [] if self._current is None else [self._record(self._current, outcome)]
        self._current = None
        for k in range(self._next, len(self.waypoints)):
            new.append(self._record(k, Outcome(False, Code.PREEMPTED, 'not walked: the route '
                                               'was preempted', t=outcome.t)))
        self._next = len(self.waypoints)
        self.ended = True
        return new


def route_record(results: Sequence[WaypointResult]) -> str:
    """The waypoints' ends as the follower's status carries them (value `route`: JSON, one
    object per waypoint: index, waypoint, reached, code, t, elapsed, distance, message)."""
    return json.dumps([r.as_dict() for r in results], separators=(',', ':'))


def parse_route_record(text: str) -> List[Dict[str, Any]]:
    """route_record's text back (what a run's outcome reads from the last status)."""
    return list(json.loads(text))


def describe_waypoint(r: Mapping[str, Any]) -> str:
    """One record's end in words: '1 (0.5, 0.5, 1.57): reached at 41.20 s, 28 mm and 0.020
    rad of its yaw from it by the odometry', or 'not reached (NO_PROGRESS at ...: why)'."""
    where = ', '.join(f'{v:g}' for v in r['waypoint'])
    head = f"{r['index']} ({where}): "
    if r.get('distance') is None:           # never walked: its message says why
        return head + f"not reached ({r['code']}: {r['message']})"
    # the heading left is the goal's yaw only at the end of a reached one that has a yaw
    turned = r['reached'] and len(r['waypoint']) == 3 and r.get('heading') is not None
    left = f"{1e3 * r['distance']:.0f} mm" + (f" and {abs(r['heading']):.3f} rad of its yaw"
                                              if turned else '') + ' from it by the odometry'
    if r['reached']:
        return head + f"reached at {r['t']:.2f} s, {left}"
    return head + f"not reached ({r['code']} at {r['t']:.2f} s, {left}: {r['message']})"


def describe_route(records: Sequence[Mapping[str, Any]], planned: int) -> str:
    """A run's route in its summary: how many of its `planned` waypoints were reached, and
    each one's end (describe_waypoint); those that had not ended when the run did, said so."""
    reached = sum(bool(r['reached']) for r in records)
    parts = [describe_waypoint(r) for r in records]
    if len(records) < planned:
        parts.append(f'{planned - len(records)} not ended when the run did')
    return f'route: {reached} of {planned} waypoints reached (' + '; '.join(parts) + ')'
