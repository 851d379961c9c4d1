"""What the integration tests check a walking graph with: its processes started from the
experiment's node description, and the tripods' alternation."""
from typing import Any, List, Mapping, Sequence

from hexapod_bringup.graph import graph_commands


def start_graph(group: Any, exp: Any, names: Sequence[str] = (),
                extra_subscribers: int = 0) -> List[str]:
    """Start the graph's processes in a ProcessGroup; returns their names."""
    cmds = graph_commands(exp, extra_subscribers=extra_subscribers)
    started = []
    for name, argv in cmds.items():
        if names and name not in names:
            continue
        group.start(name, argv)
        started.append(name)
    return started


def tripod_alternation(contact: Mapping[str, Sequence[bool]],
                       mid_swing: Mapping[str, Sequence[bool]],
                       tripods: Sequence[Sequence[str]]) -> float:
    """Fraction of the ticks with a tripod in mid-swing at which none of its feet touches
    while every foot of the other tripod does (per-leg bool sequences, one per tick)."""
    n = len(next(iter(contact.values())))
    good = total = 0
    for k in range(n):
        for a, b in ((tripods[0], tripods[1]), (tripods[1], tripods[0])):
            if all(mid_swing[leg][k] for leg in a):
                total += 1
                good += (not any(contact[leg][k] for leg in a)) and all(
                    contact[leg][k] for leg in b)
    return good / total if total else 0.0
