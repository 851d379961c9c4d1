"""Calibration of a servo config's `direction` and `offset` (docs/hardware.md, "Calibration"):
the maths, the copy of the config it writes, and the guided procedure; no ROS.

With torque off the user holds every leg in the reference posture, the standing posture of
the paper's Fig. 1(b) (coxa radially outward, femur horizontal, tibia vertical: tc 0, ctr 0,
fti -pi/2), and the present positions are read (ticks t_ref); then every joint moved by hand
a good way (20-30 deg) in the direction its angle grows, and read again (t_moved). Per joint,
with units.py's angle = direction * (ticks - centre) / ticks_per_rad + offset:

    direction = sign(t_moved - t_ref)                                         (1)
    offset    = angle_ref - direction * (t_ref - centre) / ticks_per_rad      (2)

A joint that moved less than MIN_MOVE is refused (named): its direction is not known. The
result goes to a copy of the servo config (never the file it came from, never over a file
that exists), which is loaded back and checked: every joint as computed, and each joint's
range (robot.yaml) within the servo's positions.
"""
from __future__ import annotations

from datetime import datetime, timezone
import math
from pathlib import Path
from typing import Callable, Dict, List, Mapping, Tuple

import yaml

from .units import load_servo_config, ServoConfig, ServoMap

REFERENCE = {'tc': 0.0, 'ctr': 0.0, 'fti': -math.pi / 2}    # rad, by joint suffix
MIN_MOVE = math.radians(10.0)   # rad: less and a joint's direction is not trusted
Calibration = Dict[str, Tuple[int, float]]      # joint: (direction, offset rad)

PROMPT_REFERENCE = (
    'Torque is off. Put every leg in the reference posture: coxa radially outward (tc 0), '
    'femur horizontal (ctr 0), tibia vertical, pointing down (fti -90 deg); hold them there.')
GROWS = {'tc': 'counterclockwise seen from above (left legs toward the rear, right legs '
               'toward the front)', 'ctr': 'up', 'fti': 'outward, toward a straight leg'}
PROMPT_MOVED = (
    'Now move every joint 20-30 deg the way its angle grows and hold it: coxa '
    f'{GROWS["tc"]}, femur {GROWS["ctr"]}, tibia {GROWS["fti"]}.')


def joint_calibration(servo: ServoMap, t_ref: int, t_moved: int,
                      angle_ref: float) -> Tuple[int, float]:
    """(direction, offset) of one joint, eqs. (1)-(2); ValueError if it hardly moved."""
    m = servo.model
    moved = (t_moved - t_ref) / m.ticks_per_rad
    if abs(moved) < MIN_MOVE:
        raise ValueError(f'{servo.joint} moved {math.degrees(moved):.1f} deg, less than '
                         f'{math.degrees(MIN_MOVE):g}')
    direction = 1 if moved > 0 else -1
    return direction, angle_ref - direction * (t_ref - m.centre) / m.ticks_per_rad


def calibrate(config: ServoConfig, reference: Mapping[int, int],
              moved: Mapping[int, int]) -> Calibration:
    """Every joint of the config from its servo's ticks (id -> ticks) in the two postures;
    ValueError naming every joint that could not be calibrated."""
    out: Calibration = {}
    bad: List[str] = []
    for joint, s in config.servos.items():
        if s.dxl_id not in reference or s.dxl_id not in moved:
            bad.append(f'{joint} (id {s.dxl_id}) was not read')
            continue
        try:
            out[joint] = joint_calibration(s, reference[s.dxl_id], moved[s.dxl_id],
                                           REFERENCE[joint.rsplit('_', 1)[1]])
        except ValueError as e:
            bad.append(str(e))
    if bad:
        raise ValueError('not calibrated: ' + '; '.join(bad))
    return out


def range_problems(config: ServoConfig, limits: Mapping[str, Tuple[float, float]]
                   ) -> List[str]:
    """The joints whose range (rad) the servo cannot reach with this offset (a horn
    mounted off-centre, e.g. beyond an AX's 300 deg)."""
    out = []
    for joint, s in config.servos.items():
        if joint not in limits:
            continue
        m = s.model
        for angle in limits[joint]:
            t = m.centre + s.direction * (angle - s.offset) * m.ticks_per_rad
            if not 0 <= t <= m.max_tick:
                out.append(f'{joint}: {angle:+.2f} rad is tick {t:.0f}, beyond the '
                           f"servo's 0-{m.max_tick}")
    return out


def calibrated_data(source: Mapping, result: Calibration) -> dict:
    """The servo config's data with the calibrated directions and offsets (4 decimals)."""
    data = dict(source)
    joints = {k: dict(v) for k, v in (source.get('joints') or {}).items()}
    for joint, (direction, offset) in result.items():
        joints[joint].update(direction=direction, offset=round(offset, 4))
    data['joints'] = joints
    return data


def write_copy(config: ServoConfig, result: Calibration, out: Path) -> ServoConfig:
    """The calibrated copy of `config` written to `out` (module docstring), loaded back and
    checked; FileExistsError if `out` exists (the shipped file included)."""
    out = Path(out)
    if out.exists() or (config.source and out.resolve() == Path(config.source).resolve()):
        raise FileExistsError(f'{out} exists: not overwritten (choose a new file)')
    source = yaml.safe_load(Path(config.source).read_text()) if config.source else {}
    data = calibrated_data(source, result)
    load_servo_config(data)         # refused before anything is written, naming the key
    stamp = datetime.now(timezone.utc).strftime('%Y-%m-%d %H:%M UTC')
    head = (f'# {config.source or "servo config"}, calibrated by `hexapod robot calibrate` '
            f'on {stamp}\n# (reference posture tc 0, ctr 0, fti -pi/2: docs/hardware.md)\n')
    joints = data.pop('joints')
    body = yaml.safe_dump(data, sort_keys=False) + 'joints:\n' + ''.join(
        f'  {j}: {{id: {v["id"]}, direction: {v["direction"]}, offset: {v["offset"]}}}\n'
        for j, v in joints.items())
    out.parent.mkdir(parents=True, exist_ok=True)
    with out.open('x') as f:        # exclusive: a file made meanwhile is not overwritten
        f.write(head + body)
    back = load_servo_config(out)
    wrong = [j for j, (d, o) in result.items() if back.servos[j].direction != d or
             abs(back.servos[j].offset - o) > 1e-4]
    if wrong:
        raise ValueError(f'{out}: read back, joints {wrong} differ from the calibration')
    return back


def guided(read: Callable[[], Mapping[int, int]], ask: Callable[[str], None],
           config: ServoConfig) -> Calibration:
    """The procedure (module docstring): `ask` tells the user what to do and returns when
    it is done (Enter), `read` gives the present ticks by id, torque off."""
    ask(PROMPT_REFERENCE)
    reference = read()
    ask(PROMPT_MOVED)
    moved = read()
    return calibrate(config, reference, moved)
