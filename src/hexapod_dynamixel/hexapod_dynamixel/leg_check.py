"""The legs-in-the-air check of a robot on a stand (`hexapod robot check`, docs/hardware.md):
each joint moved a few degrees in turn, its tracking error and load reported, a joint that
turns the wrong way named; no ROS.

Why the load tells a reversed joint: a servo's own feedback cannot. With its direction
wrong in the config, the goal, the present position and the present load are all mirrored
alike, and the servo tracks its (mirrored) goal perfectly. Gravity is what is not mirrored:
with the torso level and the legs in the air, a leg's CTr and FTi servos hold the weight of
what is beyond them, and a servo that reports a holding torque of the other sign than the
leg's weight asks for turns its joint the other way. The holding torques of a leg in the air
(the joint angles of Fig. 1(b): theta2 = ctr the femur's elevation, theta3 = fti the tibia's
angle to the femur, eqs. 3-4; segment masses m and centres of mass c along them, robot.yaml
and mjcf.segment_inertial; g = 9.81 m/s^2), from the potential V of femur and tibia,
tau = dV/dtheta:

    tau_ctr = g (m_f c_f cos th2 + m_t (l_f cos th2 + c_t cos(th2 + th3)))     (1)
    tau_fti = g m_t c_t cos(th2 + th3)                                          (2)
    tau_tc  = 0     (a vertical axis: the TC joint's direction is not observable here)

So the check first raises every femur by `lift` (the tibia then leans outward, and both
(1) and (2) are clearly non-zero), then moves each joint +amplitude, -amplitude and back,
reading its position and load once settled; where the load cannot tell (a TC joint), the
user may be asked, the joint held at +amplitude, whether it turned the way its angle grows.
A joint is named when it tracks worse than
`tolerance`, moves the other way than its goal, hardly moves, or holds a load of the other
sign than (1)-(2) predict with at least `MIN_LOAD_UNITS` of its servo's load resolution.
"""
from __future__ import annotations

from dataclasses import dataclass
import math
import time
from typing import Callable, Dict, List, Mapping, Optional, Sequence, Tuple

from hexapod_description.mjcf import segment_inertial
from hexapod_description.robot import RobotParams

from .calibration import GROWS
from .units import joint_limits, ServoConfig

GRAVITY = 9.81              # m/s^2
MIN_LOAD_UNITS = 3          # expected |tau| below this many effort units: not observable
Read = Callable[[], Mapping[str, Tuple[float, float]]]     # joint: (angle rad, effort N m)
Write = Callable[[Mapping[str, float]], None]              # joint: goal angle rad
Ask = Callable[[str, str], bool]            # (joint, the way it should turn): did it?


def holding_torques(robot: RobotParams, ctr: float, fti: float) -> Dict[str, float]:
    """The torques (N m) a leg in the air holds, torso level: eqs. (1)-(2)."""
    c_f = segment_inertial(robot.femur).com[0]
    c_t = segment_inertial(robot.tibia).com[0]
    m_f, m_t, l_f = robot.femur.mass, robot.tibia.mass, robot.femur.length
    tibia = m_t * c_t * math.cos(ctr + fti)
    return {'tc': 0.0, 'ctr': GRAVITY * (m_f * c_f * math.cos(ctr) + m_t * l_f *
                                         math.cos(ctr) + tibia),
            'fti': GRAVITY * tibia}


def direction_verdict(measured: float, expected: float, resolution: float) -> str:
    """'ok', 'reversed', 'not observable' (too little torque expected) or 'unclear' (a
    load too small for the one expected), from the held load's sign."""
    if abs(expected) < MIN_LOAD_UNITS * resolution:
        return 'not observable'
    if abs(measured) < max(resolution, 0.3 * abs(expected)):
        return 'unclear'
    return 'ok' if measured * expected > 0 else 'reversed'


def directions(config: ServoConfig, robot: RobotParams,
               held: Mapping[str, Tuple[float, float]]) -> Dict[str, Tuple[float, str]]:
    """Each joint's expected holding torque (N m) and direction verdict, from the angles and
    loads `held` at the check posture. A reversed CTr puts its femur on the other side of
    its centre angle (its offset: where a config and a reversed servo agree), which its
    FTi's expected torque then takes."""
    out: Dict[str, Tuple[float, str]] = {}
    for suffix in ('ctr', 'fti', 'tc'):     # each FTi after its leg's CTr
        for joint, s in config.servos.items():
            leg, kind = joint.rsplit('_', 1)
            if kind != suffix:
                continue
            ctr_servo = config.servos[f'{leg}_ctr']
            ctr = held[f'{leg}_ctr'][0]
            if out.get(f'{leg}_ctr', (0, ''))[1] == 'reversed':
                ctr = 2 * ctr_servo.offset - ctr
            expected = holding_torques(robot, ctr, held[f'{leg}_fti'][0])[kind]
            out[joint] = (expected, direction_verdict(held[joint][1], expected,
                                                      abs(config.effort(s, 1))))
    return out


@dataclass
class JointResult:
    joint: str
    moved: Tuple[float, float]      # rad, the present position's change for +amp, -amp
    error: float                    # rad, the largest |goal - present| once settled
    load: Tuple[float, float]       # N m at +amp, -amp
    held: float                     # N m held at the check posture
    expected: float                 # N m, eqs. (1)-(2)
    direction: str                  # direction_verdict's
    problems: List[str]


def judge(joint: str, amplitude: float, tolerance: float, moved: Tuple[float, float],
          error: float, direction: str) -> List[str]:
    """What is wrong with one joint's moves (module docstring)."""
    out = []
    if direction == 'reversed':
        out.append('reversed: it holds its load the other way round, it turns opposite to '
                   "the config's direction")
    elif direction == 'reversed (seen)':
        out.append("reversed: seen turning opposite to the config's direction")
    if any(abs(m) < 0.3 * amplitude for m in moved):
        out.append(f'hardly moves ({math.degrees(min(map(abs, moved))):.1f} deg of '
                   f'{math.degrees(amplitude):.1f})')
    elif moved[0] < 0 < moved[1]:
        out.append('moves opposite to its goal')
    if error > tolerance:
        out.append(f'tracking error {math.degrees(error):.1f} deg > '
                   f'{math.degrees(tolerance):g}')
    return out


def check_posture(start: Mapping[str, float], lift: float,
                  limits: Mapping[str, Tuple[float, float]]) -> Dict[str, float]:
    """The posture of the check: each coxa where it is, each femur raised by `lift` from
    horizontal, each tibia at -pi/2 to it; within the joint limits."""
    out = {}
    for joint, q in start.items():
        suffix = joint.rsplit('_', 1)[1]
        target = {'tc': q, 'ctr': lift, 'fti': -math.pi / 2}[suffix]
        lo, hi = limits[joint]
        out[joint] = min(max(target, lo), hi)
    return out


def ramp(write: Write, start: Mapping[str, float], end: Mapping[str, float],
         seconds: float, steps: int = 25) -> None:
    """Goals from `start` to `end` in `steps` equal steps over `seconds`."""
    for k in range(1, steps + 1):
        write({j: start[j] + (end[j] - start[j]) * k / steps for j in end})
        time.sleep(seconds / steps)


def move_joint(joint: str, posture: Mapping[str, float], amplitude: float,
               limits: Mapping[str, Tuple[float, float]], read: Read, write: Write,
               settle: float, at_plus: Callable[[], None] = lambda: None
               ) -> Tuple[List[float], List[float], float]:
    """One joint to posture +amplitude, -amplitude and back, the others held; (moved,
    loads, largest tracking error), once settled each time; `at_plus` called while the
    joint is at +amplitude."""
    lo, hi = limits[joint]
    moved, loads, error = [], [], 0.0
    base = read()[joint][0]
    for sign in (1, -1):
        goal = min(max(posture[joint] + sign * amplitude, lo), hi)
        write({**posture, joint: goal})
        time.sleep(settle)
        q, effort = read()[joint]
        moved.append(q - base)
        loads.append(effort)
        error = max(error, abs(goal - q))
        if sign > 0:
            at_plus()
    write(dict(posture))
    time.sleep(settle)
    return moved, loads, error


Hook = Callable[[], None]


def seen(joint: str, ask: Optional[Ask], verdict: str) -> Tuple[Hook, List[str]]:
    """Where the load cannot tell (a TC joint), `ask` the user, the joint at +amplitude,
    whether it turned the way its angle grows (GROWS); the answer lands in the list."""
    answer: List[str] = []
    if ask is None or verdict != 'not observable':
        return (lambda: None), answer
    way = GROWS[joint.rsplit('_', 1)[1]]
    return (lambda: answer.append('ok (seen)' if ask(joint, way) else 'reversed (seen)')), \
        answer


def run_check(config: ServoConfig, robot: RobotParams, joints: Sequence[str], read: Read,
              write: Write, amplitude: float, lift: float, tolerance: float,
              settle: float = 0.3, ask: Optional[Ask] = None) -> List[JointResult]:
    """The check (module docstring) of `joints`, torque on (the caller's, as off after);
    from the posture it finds to the check's and back at the end, each in 3 x `settle` s.
    `ask`: the user's eyes for the joints the load cannot tell (seen)."""
    limits = joint_limits(robot)
    start = {j: q for j, (q, _) in read().items()}
    posture = check_posture(start, lift, limits)
    ramp(write, start, posture, 3 * settle)
    time.sleep(settle)
    held = read()
    verdicts = directions(config, robot, held)
    out = []
    for joint in joints:
        expected, direction = verdicts[joint]
        at_plus, answer = seen(joint, ask, direction)
        moved, loads, error = move_joint(joint, posture, amplitude, limits, read, write,
                                         settle, at_plus)
        direction = answer[0] if answer else direction
        out.append(JointResult(joint, (moved[0], moved[1]), error, (loads[0], loads[1]),
                               held[joint][1], expected, direction,
                               judge(joint, amplitude, tolerance, (moved[0], moved[1]),
                                     error, direction)))
    ramp(write, posture, start, 3 * settle)
    return out


def check_table(results: Sequence[JointResult]) -> str:
    """A row per joint: moves (deg), tracking error, loads, the direction verdict."""
    head = ('joint', 'moved +/- (deg)', 'error (deg)', 'load +/- (N m)', 'held / expected',
            'direction', 'verdict')
    rows = [head] + [(r.joint, f'{math.degrees(r.moved[0]):+.1f} / '
                      f'{math.degrees(r.moved[1]):+.1f}', f'{math.degrees(r.error):.2f}',
                      f'{r.load[0]:+.3f} / {r.load[1]:+.3f}',
                      f'{r.held:+.3f} / {r.expected:+.3f}', r.direction,
                      '; '.join(r.problems) or 'ok') for r in results]
    widths = [max(len(row[k]) for row in rows) for k in range(len(head) - 1)]
    return '\n'.join('  '.join(c.ljust(w) for c, w in zip(row, widths)) + '  ' + row[-1]
                     for row in rows)


def joints_of(spec: Optional[str], config: ServoConfig) -> List[str]:
    """'lf_ctr,lf_fti' (or None: every joint of the config) -> the joints, checked."""
    if not spec:
        return list(config.servos)
    joints = [j.strip() for j in spec.split(',') if j.strip()]
    unknown = [j for j in joints if j not in config.servos]
    if unknown or not joints:
        raise ValueError(f'joints {unknown or spec!r}: not in the servo config (its joints: '
                         f'{", ".join(config.servos)})')
    return joints
