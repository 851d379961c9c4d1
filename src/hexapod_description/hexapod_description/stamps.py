"""Message stamps (builtin_interfaces/Time, or anything with sec and nanosec) as numbers; one
definition for every node and tool; no ROS."""
from typing import Any


def stamp_ns(stamp: Any) -> int:
    """The stamp in integer nanoseconds (exact: the key of a tick)."""
    return stamp.sec * 1_000_000_000 + stamp.nanosec


def stamp_s(stamp: Any) -> float:
    """The stamp in seconds (a float: for arithmetic on times, not for keys)."""
    return stamp.sec + stamp.nanosec * 1e-9
