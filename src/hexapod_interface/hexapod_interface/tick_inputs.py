"""A node's inputs assembled per tick; no ROS.

Each tick t_k a node needs some inputs stamped t_k, arriving on several topics in any order (a
leg: the planner's target, its foot wrench and the joint states; the planner with posture
control: the joint states, the six foot wrenches and the IMU). A tick is complete once all of
them are in. One whose inputs are still incomplete `timeout` wall seconds after the first of them
arrived is overdue: the leg answers it with a hold. Answering a tick supersedes every older
incomplete one, and inputs of a tick already answered are ignored.
"""
from __future__ import annotations

from typing import Any, Dict, List, Optional, Sequence, Tuple

KEYS = ('target', 'wrench', 'joints')     # a leg's


class TickInputs:

    def __init__(self, keys: Sequence[str] = KEYS) -> None:
        self.keys = tuple(keys)
        self._inputs: Dict[int, Dict[str, Any]] = {}     # stamp ns -> key -> value
        self._first_seen: Dict[int, float] = {}         # stamp ns -> time of its first input
        self.answered = -1                              # the newest tick answered (ns)

    def add(self, ns: int, key: str, value: Any, now: float) -> Optional[Dict[str, Any]]:
        """Store one input of tick `ns` (at time `now`); the tick's inputs once all are in
        (then it is no longer held here), else None."""
        if ns <= self.answered:
            return None
        slot = self._inputs.setdefault(ns, {})
        self._first_seen.setdefault(ns, now)
        slot[key] = value
        if len(slot) < len(self.keys):
            return None
        self._drop(ns)
        return slot

    def overdue(self, now: float, timeout: float) -> List[Tuple[int, Dict[str, Any]]]:
        """(ns, the inputs it has) of every incomplete tick whose first input came `timeout`
        or more before `now`, oldest first; they are no longer held here."""
        due = []
        for ns in sorted(self._inputs):
            if now - self._first_seen.get(ns, now) < timeout:
                continue
            slot = self._inputs[ns]
            self._drop(ns)
            if ns > self.answered:
                due.append((ns, slot))
        return due

    def answer(self, ns: int) -> None:
        """Tick `ns` was answered: every older incomplete tick is superseded."""
        self.answered = max(self.answered, ns)
        for old in [k for k in self._inputs if k < ns]:
            self._drop(old)

    def missing(self, slot: Dict[str, Any]) -> List[str]:
        return [k for k in self.keys if k not in slot]

    def _drop(self, ns: int) -> None:
        self._inputs.pop(ns, None)
        self._first_seen.pop(ns, None)
