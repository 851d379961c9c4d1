"""Bring-up of an LX-16A robot over its bus, the driver not running (one program owns the
port); no ROS. Nothing here loads a servo: the torque stays as it is (off after power-up).

    python -m hexapod_lx16a.bringup scan [--port /dev/ttyUSB0] [--servo-config FILE]
    python -m hexapod_lx16a.bringup id [--port ...]            # the one servo connected
    python -m hexapod_lx16a.bringup set-id NEW [--port ...]    # give it the id NEW

scan: every servo of the config, in the joints' order: its position (0-1000) and the joint
angle the config makes of it (deg), its temperature and voltage, its stored angle offset;
each problem named: not answering, a position outside the joint's limits (a wrong offset or
direction, or a joint to move), a temperature or voltage outside the config's limits.
Exit 0 when there is none, 1 otherwise. id and set-id talk to the servo alone on the bus
(ID_READ / ID_WRITE to the broadcast id): how each servo gets its joint's id before
assembly.
"""
from __future__ import annotations

import argparse
import math
import sys
from typing import List, Sequence, Tuple

from hexapod_description.robot import load_robot
from hexapod_dynamixel.units import joint_limits

from . import protocol as P
from .bus import Bus
from .config import load_config, Lx16aConfig


def scan(bus: Bus, config: Lx16aConfig, limits) -> Tuple[List[str], List[str]]:
    """(table lines, problems) of every servo (module docstring)."""
    lines = [f'{"joint":8} {"id":>3} {"pos":>5} {"angle":>7} {"temp":>5} {"volt":>5} '
             f'{"offset":>6}']
    problems = []
    t_max, (v_lo, v_hi) = config.max_temperature, config.voltage_range
    for s in config.ordered():
        pos = bus.read(s.servo_id, P.POS_READ)
        if pos is None:
            lines.append(f'{s.joint:8} {s.servo_id:3} {"-":>5}  not answering')
            problems.append(f'{s.joint} (id {s.servo_id}) not answering')
            continue
        temp = bus.health(s.servo_id, P.TEMP_READ)
        volts = bus.health(s.servo_id, P.VIN_READ)
        offset = bus.read(s.servo_id, P.ANGLE_OFFSET_READ)
        angle = s.to_angle(pos)
        lines.append(f'{s.joint:8} {s.servo_id:3} {pos:5} {math.degrees(angle):7.1f} '
                     f'{_num(temp, ".0f"):>5} {_num(volts, ".2f"):>5} {_num(offset, "d"):>6}')
        lo, hi = limits[s.joint]
        if not lo <= angle <= hi:
            problems.append(f'{s.joint} at {math.degrees(angle):.1f} deg, outside its limits '
                            f'[{math.degrees(lo):.0f}, {math.degrees(hi):.0f}] deg: check its '
                            'offset and direction')
        if temp is not None and temp >= t_max:
            problems.append(f'{s.joint} at {temp:.0f} C >= {t_max:g} C')
        if volts is not None and not v_lo <= volts <= v_hi:
            problems.append(f'{s.joint} at {volts:.2f} V outside [{v_lo:g}, {v_hi:g}] V')
    return lines, problems


def _num(value, fmt: str) -> str:
    return '-' if value is None else format(value, fmt)


def main(argv: Sequence[str] = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    parser.add_argument('what', choices=('scan', 'id', 'set-id'))
    parser.add_argument('new_id', nargs='?', type=int, help='set-id: the id to give')
    parser.add_argument('--port', default='/dev/ttyUSB0')
    parser.add_argument('--servo-config', default='')
    parser.add_argument('--robot-file', default='')
    a = parser.parse_args(argv)
    if (a.what == 'set-id') != (a.new_id is not None):
        parser.error('set-id takes the new id; scan and id take none')
    config = load_config(a.servo_config)
    import serial
    with serial.Serial(a.port, config.baudrate, timeout=0.002) as port:
        bus = Bus(port, 0.05, config.baudrate)
        if a.what == 'scan':
            lines, problems = scan(bus, config, joint_limits(
                load_robot(a.robot_file or config.robot or None)))
            print('\n'.join(lines + [f'problem: {p}' for p in problems] +
                            [f'{len(problems)} problems']))
            return 1 if problems else 0
        found = bus.read(P.BROADCAST_ID, P.ID_READ)
        if found is None:
            print('no answer: connect one servo alone (and power it)')
            return 1
        if a.what == 'set-id':
            bus.set_id(P.BROADCAST_ID, a.new_id)
            found = bus.read(P.BROADCAST_ID, P.ID_READ)
        print(f'the servo on the bus has id {found}')
        return 0 if a.what == 'id' or found == a.new_id else 1


if __name__ == '__main__':
    sys.exit(main())
