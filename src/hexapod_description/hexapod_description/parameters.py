"""Node parameters as data; no ROS.

One `Param` per parameter: its name, default, description, and the hard bounds (a range, or
choices). The node declares it from this (ros_interface.declare_param: a ParameterDescriptor
with the range, read-only where it is) and an experiment config is checked against the same
`Param` when it loads (experiment.py), so a value a node would refuse is refused before any
node starts, with the key's name.
"""
from __future__ import annotations

from dataclasses import dataclass
import math
from typing import Any, Dict, Mapping, Optional, Sequence, Tuple


@dataclass(frozen=True)
class Param:
    name: str
    default: Any                      # its type is the parameter's type (bool, int, float, str)
    description: str
    range: Optional[Tuple[float, float]] = None     # closed interval, for numbers
    choices: Tuple[str, ...] = ()                   # for strings
    read_only: bool = False

    def check(self, value: Any) -> Any:
        """The value, typed (an int is a float where the parameter is one); ValueError naming
        the parameter when it has the wrong type, is not finite, or is out of bounds."""
        kind = type(self.default)
        if kind in (list, tuple):
            if not isinstance(value, (list, tuple)):
                raise ValueError(f'{self.name}: must be a list, got {value!r}')
            return list(value)
        if kind is float and isinstance(value, int) and not isinstance(value, bool):
            value = float(value)
        if type(value) is not kind:
            raise ValueError(f'{self.name}: must be {_KIND[kind]}, got {value!r}')
        if kind is float and not math.isfinite(value):
            raise ValueError(f'{self.name}: must be a finite number, got {value!r}')
        if self.range is not None and not self.range[0] <= value <= self.range[1]:
            raise ValueError(f'{self.name}: must be in [{self.range[0]:g}, {self.range[1]:g}], '
                             f'got {value!r}')
        if self.choices and value not in self.choices:
            raise ValueError(f'{self.name}: must be one of {", ".join(self.choices)}, '
                             f'got {value!r}')
        return value


_KIND = {bool: 'true or false', int: 'an integer', float: 'a number', str: 'a string'}


def check_values(params: Sequence[Param], values: Mapping[str, Any]) -> Dict[str, Any]:
    """Each value checked by its Param; an unknown name is refused with the known ones."""
    known = {p.name: p for p in params}
    out = {}
    for name, value in values.items():
        if name not in known:
            raise ValueError(f'{name}: unknown parameter; known: {", ".join(sorted(known))}')
        out[name] = known[name].check(value)
    return out


def defaults(params: Sequence[Param]) -> Dict[str, Any]:
    return {p.name: p.default for p in params}


# shared by every node that ticks (the bridge, the legs) and by the experiment config
CONTROL_RATE = Param('control_rate', 20.0, 'control ticks per second (Hz); 1/rate must be a '
                     'multiple of physics_dt', (1.0, 2000.0), read_only=True)
# the touchdown threshold (Sect. 3: 1.0 N): the legs' contact detection, and the load whose
# crossings the sim bridge reports on /sim/foot_loads
FORCE_THRESHOLD = Param('force_threshold', 1.0, 'normal load that ends a swing (N)',
                        (1e-3, 1000.0))
# a run's length: the experiment's (sim seconds) and its driver's, at most a day; a driver stops
# by itself at the end of its run (the bridge in sim time, a robot driver from its first accepted
# command). Read-only: nothing on the domain may cut a run short
MAX_DURATION = 86400.0
RUN_DURATION = Param('duration', 0.0, 'exit cleanly after this many seconds of the run (the '
                     'bridge: sim time; a robot driver: from its first accepted command); 0 '
                     'runs until shut down', (0.0, MAX_DURATION), read_only=True)
# the robot interface's watchdog (docs/robot_interface.md), in the bridge and in a real driver:
# a safety limit, so read-only (nothing on the domain can disable it) and bounded
COMMAND_TIMEOUT = Param('command_timeout', 0.5, 'watchdog: wall seconds without a command '
                        'before the driver goes safe (the sim holds posture; a robot turns '
                        'torque off)', (0.01, 5.0), read_only=True)


def check_bounds(params: Any, bounds: Mapping[str, Tuple[float, float]]) -> Any:
    """`params` (a dataclass of a core module), each of whose `bounds` fields is a finite
    number within its range; ValueError naming the first that is not."""
    for name, (lo, hi) in bounds.items():
        v = getattr(params, name)
        if isinstance(v, bool) or not (isinstance(v, (int, float)) and math.isfinite(v)
                                       and lo <= v <= hi):
            raise ValueError(f'{name} must be a finite number in [{lo:g}, {hi:g}], got {v!r}')
    return params
