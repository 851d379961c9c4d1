"""The leg controller's tunable parameters (the experiment config's `legs:` section), their
bounds, and LegParams built from them; no ROS. leg_node declares exactly these."""
from __future__ import annotations

from typing import Any, Mapping, Tuple

from hexapod_description.parameters import defaults, FORCE_THRESHOLD, Param

from .contact import ContactParams
from .elevator import ElevatorParams
from .impedance import ImpedanceFilter
from .leg import LegParams, NORMAL_AXES

_D = LegParams()
LEG_PARAMETERS: Tuple[Param, ...] = (
    Param('adaptive', _D.adaptive, 'reactive contact behaviour and impedance (false: the '
          'paper case 1)'),
    Param('omega_n', _D.omega_n, 'impedance natural frequency, eq. 7 (rad/s)', (1.0, 5000.0)),
    Param('zeta', _D.zeta, 'impedance damping ratio, eq. 8', (0.0, 10.0)),
    Param('virtual_mass', _D.virtual_mass, 'M of eq. 6 (kg); the paper: a third of the robot '
          'mass', (1e-3, 100.0), read_only=True),
    FORCE_THRESHOLD,
    Param('hysteresis', _D.contact.hysteresis, 'touchdown / lift-off hysteresis (N), below '
          'force_threshold; 0 off', (0.0, 1000.0)),
    Param('min_swing_progress', _D.contact.min_swing_progress, 'earliest swing progress at '
          'which a touchdown counts', (0.0, 0.99)),
    Param('normal_axis', _D.normal_axis, 'normal load: tibia (sensor force z) or base_z '
          '(vertical in base_link)', choices=NORMAL_AXES, read_only=True),
    Param('ground_search_depth', _D.ground_search_depth, 'late-touchdown search depth (m); '
          '0 off', (0.0, 0.1)),
    Param('ground_search_speed', _D.ground_search_speed, 'late-touchdown search speed (m/s)',
          (1e-3, 1.0)),
    Param('elevator_height', _D.elevator.height, 'elevator reflex: how much higher a swing '
          'that struck an obstacle goes (m); 0 off', (0.0, 0.2)),
    Param('elevator_force', _D.elevator.force, 'elevator reflex: the horizontal load of a '
          'strike (N)', (1e-3, 1000.0)),
    Param('input_timeout', 0.25, "wall seconds to wait for a tick's missing inputs before "
          'holding', (1e-3, 60.0)),
)
# changeable while the node runs (from the next tick, on a fresh controller state)
DYNAMIC = tuple(p.name for p in LEG_PARAMETERS if not p.read_only)


def leg_params(values: Mapping[str, Any], dt: float) -> LegParams:
    """LegParams from parameter values (missing ones at their defaults), validated with the
    constraints between them (hysteresis below the threshold) and the impedance filter's at
    the control period dt; ValueError names the parameter."""
    v = {**defaults(LEG_PARAMETERS), **values}
    params = LegParams(
        adaptive=v['adaptive'], omega_n=v['omega_n'], zeta=v['zeta'],
        virtual_mass=v['virtual_mass'],
        contact=ContactParams(force_threshold=v['force_threshold'], hysteresis=v['hysteresis'],
                              min_swing_progress=v['min_swing_progress']),
        normal_axis=v['normal_axis'], ground_search_depth=v['ground_search_depth'],
        ground_search_speed=v['ground_search_speed'],
        elevator=ElevatorParams(v['elevator_height'], v['elevator_force']))
    params.validate()
    ImpedanceFilter(params.virtual_mass, params.omega_n, params.zeta, dt)
    return params
