"""The gait planner's gait parameters (the experiment config's `gait:` section), their bounds,
and GaitParams built from them; no ROS. planner_node declares exactly these."""
from __future__ import annotations

from typing import Any, Mapping, Tuple

from hexapod_description.parameters import defaults, Param

from .gait import GaitParams, GAITS, MAX_STROKE

_D = GaitParams()
GAIT_PARAMETERS: Tuple[Param, ...] = tuple(Param(*a, read_only=True) for a in (
    ('gait', _D.gait, f'gait: {", ".join(GAITS)}', None, tuple(GAITS)),
    ('swing_period', _D.swing_period, 'swing duration (s)', (0.05, 60.0)),
    ('stance_period', _D.stance_period, 'stance duration (s); 0: (groups - 1) x swing_period',
     (0.0, 600.0)),
    ('step_height', _D.step_height, 'swing apex above lift-off (m)', (0.0, 0.15)),
    ('stroke', _D.stroke, 'step stroke of the default straight walk (m); body speed = '
     'stroke / stance_period', (0.0, MAX_STROKE)),
    ('start_time', _D.start_time, 'sim time at which the gait starts; feet stand at home '
     'before (s)', (0.0, 1e6)),
))


def gait_params(values: Mapping[str, Any]) -> GaitParams:
    """GaitParams from parameter values (missing ones at their defaults), validated with the
    constraints between them (a gait's stance long enough for one group to swing at a time);
    ValueError names the parameter."""
    return GaitParams(**{**defaults(GAIT_PARAMETERS), **values}).validate()
