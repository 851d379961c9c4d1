"""Message stamps (builtin_interfaces/Time, or anything with sec and nanosec) as numbers and
back; one definition for every node and tool; no ROS."""
from typing import Any, Tuple

NS_PER_S = 1_000_000_000


def ns_of(sec: int, nanosec: int) -> int:
    """Seconds and nanoseconds (a stamp's fields) in integer nanoseconds."""
    return sec * NS_PER_S + nanosec


def stamp_ns(stamp: Any) -> int:
    """The stamp in integer nanoseconds (exact: the key of a tick)."""
    return ns_of(stamp.sec, stamp.nanosec)


def stamp_s(stamp: Any) -> float:
    """The stamp in seconds (a float: for arithmetic on times, not for keys)."""
    return stamp.sec + stamp.nanosec * 1e-9


def sec_nanosec(ns: int) -> Tuple[int, int]:
    """Integer nanoseconds as a stamp's (sec, nanosec), nanosec in [0, 1e9)."""
    return divmod(int(ns), NS_PER_S)
