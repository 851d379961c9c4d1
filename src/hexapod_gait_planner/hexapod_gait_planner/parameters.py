"""The gait planner's gait parameters (the experiment config's `gait:` section), their bounds,
and GaitParams built from them; no ROS. planner_node declares exactly these."""
from __future__ import annotations

from typing import Any, Mapping, Tuple

from hexapod_description.parameters import defaults, Param

from hexapod_description.robot import START_POSES

from .adaptation import AdaptationParams, BOUNDS as ADAPTATION_BOUNDS
from .gait import GaitParams, GAITS, MAX_STROKE
from .guard import GUARD_BOUNDS, GuardParams
from .posture import BOUNDS, POSE_BOUNDS, PostureParams
from .velocity import VelocityLimits

_D = GaitParams()
GAIT_PARAMETERS: Tuple[Param, ...] = (
    # changeable at run time: the planner switches at the next moment every foot is down
    Param('gait', _D.gait, f'gait: {", ".join(GAITS)}; set at run time, it switches at the '
          'next moment every foot is on the ground', None, tuple(GAITS)),
) + tuple(Param(*a, read_only=True) for a in (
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


_P = PostureParams()
_POSTURE_DOC = {
    'height_gain': 'body height loop gain k_h of (P2) (1/s); 0 off',
    'level_gain': 'IMU levelling loop gain k_l of (P3) (1/s); 0 off',
    'max_height_rate': 'fastest body rise or descent (m/s)',
    'max_tilt_rate': 'fastest body roll/pitch change (rad/s)',
    'max_tilt': 'largest tilt of the torso from the walk plane that levelling gives (rad)',
    'min_plane_area': 'smallest triangle of feet in contact for a walk plane (m^2)',
    'plane_load': 'load from which a foot counts for the walk plane (N; below the touchdown '
                  'threshold)',
}
_A = AdaptationParams()
_ADAPTATION_DOC = {
    'relief_memory': 'stride adaptation: tau of (A2), how long a felt relief is remembered (s)',
    'relief_deadband': 'stride adaptation: d_0 of (A2), relief below this changes nothing (m)',
    'step_height_gain': 'stride adaptation: k_s of (A3), swing rise per metre of relief',
    'max_step_rise': 'stride adaptation: the largest swing rise of (A3) (m)',
    'body_rise_gain': 'stride adaptation: k_b of (A4), body rise per metre of relief',
    'max_body_rise': 'stride adaptation: the largest body rise of (A4) (m)',
}
# the experiment config's `posture:` section (posture.py, docs/posture.md); off in Table 1
POSTURE_PARAMETERS: Tuple[Param, ...] = (
    Param('posture_control', False, 'body posture control: height above the walk plane of '
          'the feet in contact and IMU levelling (posture.py); false: the paper\'s '
          'controller', read_only=True),
    *(Param(name, getattr(_P, name), doc, BOUNDS[name], read_only=True)
      for name, doc in _POSTURE_DOC.items()),
    Param('height_offset', 0.0, 'the torso\'s height reference over its standing clearance '
          'from the start (m; a /cmd_body_pose replaces it)', (-POSE_BOUNDS['height'],
                                                               POSE_BOUNDS['height']),
          read_only=True),
    Param('stride_adaptation', False, 'stride adaptation online (adaptation.py): swing and '
          'body heights from the relief the feet felt; needs posture_control', read_only=True),
    *(Param(name, getattr(_A, name), doc, ADAPTATION_BOUNDS[name], read_only=True)
      for name, doc in _ADAPTATION_DOC.items()),
)


def adaptation_params(values: Mapping[str, Any]) -> AdaptationParams:
    """AdaptationParams from parameter values (missing ones at their defaults), validated;
    ValueError names the parameter."""
    v = {**defaults(POSTURE_PARAMETERS), **values}
    return AdaptationParams(**{k: v[k] for k in _ADAPTATION_DOC}).validate()


def check_posture(values: Mapping[str, Any]) -> PostureParams:
    """The `posture:` section's values as the planner takes them (PostureParams,
    AdaptationParams) and what needs posture control; ValueError names the key."""
    v = {**defaults(POSTURE_PARAMETERS), **values}
    for key in ('height_offset', 'stride_adaptation'):
        if v[key] and not v['posture_control']:
            raise ValueError(f'{key} needs posture_control (the walk plane, the height loop)')
    adaptation_params(values)
    return posture_params(values)


def posture_params(values: Mapping[str, Any]) -> PostureParams:
    """PostureParams from parameter values (missing ones at their defaults; posture_control
    itself is not one), validated; ValueError names the parameter."""
    v = {**defaults(POSTURE_PARAMETERS), **values}
    return PostureParams(**{k: v[k] for k in _POSTURE_DOC}).validate()


_G = GuardParams()
# the experiment config's `guard:` section (guard.py); off in Table 1
GUARD_PARAMETERS: Tuple[Param, ...] = (
    Param('tip_over_guard', False, 'stop the walk and lower the body beyond a tilt or tilt '
          'rate (guard.py); false: the paper\'s controller', read_only=True),
    Param('guard_max_tilt', _G.max_tilt, 'tip-over guard: the torso\'s tilt from the '
          'vertical that halts the walk (rad)', GUARD_BOUNDS['max_tilt'], read_only=True),
    Param('guard_max_tilt_rate', _G.max_tilt_rate, 'tip-over guard: the tilt rate that halts '
          'the walk (rad/s)', GUARD_BOUNDS['max_tilt_rate'], read_only=True),
)


def guard_params(values: Mapping[str, Any]) -> GuardParams:
    """GuardParams from parameter values (missing ones at their defaults), validated."""
    v = {**defaults(GUARD_PARAMETERS), **values}
    return GuardParams(v['guard_max_tilt'], v['guard_max_tilt_rate']).validate()


_L = VelocityLimits()
# the planner's own parameters beyond the gait, posture and guard sections (core.PlannerCore)
PLANNER_PARAMETERS: Tuple[Param, ...] = (
    Param('cmd_vel_timeout', 0.5, 'seconds (sim time) after which a /cmd_vel is stale and the '
          'walk stops', (0.01, 1e6)),
    Param('max_linear_speed', _L.max_linear, '/cmd_vel: the largest vx, vy walked (m/s; '
          'beyond: clamped; beyond 10 x: refused)', (1e-4, 1.0), read_only=True),
    Param('max_angular_speed', _L.max_angular, '/cmd_vel: the largest wz walked (rad/s)',
          (1e-4, 5.0), read_only=True),
    Param('max_linear_accel', _L.max_linear_accel, '/cmd_vel: how fast vx, vy follow a '
          'command (m/s^2)', (1e-4, 10.0), read_only=True),
    Param('max_angular_accel', _L.max_angular_accel, '/cmd_vel: how fast wz follows a '
          'command (rad/s^2)', (1e-4, 50.0), read_only=True),
    Param('start_pose', 'standing', 'the robot at the start: standing, or lying (it stands '
          'up first, then walks); lying also offers the /stand_up and /sit_down services',
          choices=tuple(START_POSES), read_only=True),
    Param('stand_sit', False, 'offer /stand_up and /sit_down (std_srvs/Trigger) while '
          'standing too', read_only=True),
    Param('max_joint_speed', 1.0, 'stand-up, sit-down: the fastest joint (rad/s)',
          (0.05, 20.0), read_only=True),
)
# every parameter PlannerCore is built from (core.PlannerCore.from_parameters)
CORE_PARAMETERS: Tuple[Param, ...] = (GAIT_PARAMETERS + POSTURE_PARAMETERS + GUARD_PARAMETERS
                                      + PLANNER_PARAMETERS)
