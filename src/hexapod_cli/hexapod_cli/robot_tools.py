"""`hexapod robot scan|calibrate|check`: bring-up of a robot on a stand, over its servo port
through the vendor's dynamixel-sdk (hexapod_dynamixel's bringup.py, calibration.py,
leg_check.py hold the logic; this is their command line); no ROS. Stop the driver first:
one program owns a serial port. Every command leaves the torque off, however it ends.
"""
from __future__ import annotations

import argparse
import math
import sys
import time
from typing import Any, Callable

DOC = ('Without hardware, run them against the emulator: python -m '
       'hexapod_dynamixel_emulator.emulator --servo-link /tmp/r/dxl --sensor-link /tmp/r/board '
       '[--servo-config phantomx] [--stand 0.3] [faults], then --port /tmp/r/dxl.')


def _config(args):
    from hexapod_dynamixel.units import load_servo_config
    return load_servo_config(args.servo_config)


def cmd_scan(args) -> int:
    from hexapod_dynamixel.bringup import parse_ids, scan, scan_summary, scan_table, servo_bus
    from hexapod_dynamixel.faults import HealthLimits
    config = _config(args)
    ids = parse_ids(args.ids)
    limits = HealthLimits.of(config.model)
    print(f'{args.port}: Protocol {config.protocol:g} at {config.baudrate} baud, ids '
          f'{args.ids} and the config\'s ({config.source}: {len(config.servos)} '
          f'{config.model.name}); limits {limits.min_voltage:g}-{limits.max_voltage:g} V, '
          f'below {limits.max_temperature:g} C', flush=True)
    with servo_bus(config, args.port) as bus:
        rows = scan(bus, config, ids, limits)
    print(scan_table(rows))
    summary, clean = scan_summary(rows, config)
    print(summary)
    return 0 if clean else 1


def _asker(args) -> Callable[[str], None]:
    """The prompts: wait for Enter on standard input, or (--yes) `--hold` s each."""
    def ask(text: str) -> None:
        print(text, flush=True)
        if args.yes:
            print(f'(--yes: reading in {args.hold:g} s)', flush=True)
            time.sleep(args.hold)
            return
        print('Press Enter when they are there.', flush=True)
        if not sys.stdin.readline():
            raise RuntimeError('no answer on standard input: calibration stopped, nothing '
                               'written')
    return ask


def cmd_calibrate(args) -> int:
    from pathlib import Path
    from hexapod_description.robot import load_robot
    from hexapod_dynamixel.bringup import Joints, require_servos, servo_bus
    from hexapod_dynamixel.calibration import guided, range_problems, write_copy
    from hexapod_dynamixel.units import joint_limits
    config = _config(args)
    if Path(args.out).exists():
        raise FileExistsError(f'{args.out} exists: not overwritten (choose a new file)')
    limits = joint_limits(load_robot(args.robot_file or config.robot or None))
    with servo_bus(config, args.port) as bus:
        require_servos(bus, config)
        if bus.torque(False):
            raise RuntimeError('torque off was not acknowledged by every servo: scan the bus')
        result = guided(Joints(bus, config, limits).ticks, _asker(args), config)
    back = write_copy(config, result, Path(args.out))
    for joint, (direction, offset) in result.items():
        old = config.servos[joint]
        print(f'  {joint:7s} id {old.dxl_id:3d}  direction {old.direction:+d} -> '
              f'{direction:+d}  offset {old.offset:+.4f} -> {offset:+.4f} rad')
    print(f'written: {args.out} (loaded back: {len(back.servos)} joints); use it with '
          f'--servo-config {args.out}')
    problems = range_problems(back, limits)
    for p in problems:
        print(f'warning: {p}')
    return 1 if problems else 0


def _did_it(joint: str, way: str) -> bool:
    """The user's answer (standard input): did `joint` turn `way`?"""
    print(f'{joint} is now turned a few degrees: did it turn {way}? [y/n] ', end='',
          flush=True)
    answer = sys.stdin.readline()
    if not answer:
        raise RuntimeError('no answer on standard input: check stopped')
    return answer.strip().lower() in ('y', 'yes')


def cmd_check(args) -> int:
    from hexapod_description.robot import load_robot
    from hexapod_dynamixel.bringup import Joints, require_servos, servo_bus
    from hexapod_dynamixel.leg_check import check_table, joints_of, run_check
    from hexapod_dynamixel.units import joint_limits
    config = _config(args)
    joints = joints_of(args.joints, config)
    robot = load_robot(args.robot_file or config.robot or None)
    print(f'{args.port}: checking {len(joints)} joints, {args.amplitude:g} deg each, femurs '
          f'raised {args.lift:g} deg; the robot must be on a stand, legs free', flush=True)
    with servo_bus(config, args.port) as bus:
        require_servos(bus, config)
        if bus.torque(True):
            raise RuntimeError('torque on was not acknowledged by every servo: scan the bus')
        print('torque on: to the check posture, then each joint in turn (Ctrl-C: torque '
              'off)', flush=True)
        io = Joints(bus, config, joint_limits(robot))
        results = run_check(config, robot, joints, io.read, io.write,
                            math.radians(args.amplitude), math.radians(args.lift),
                            math.radians(args.tolerance), args.settle,
                            _did_it if args.ask else None)
    print(check_table(results))
    bad = [r.joint for r in results if r.problems]
    print(f'{len(results) - len(bad)} of {len(results)} joints ok' +
          (f'; problems: {", ".join(bad)}' if bad else '') + '; torque off')
    return 1 if bad else 0


def _within(least: float, most: float) -> Callable[[str], float]:
    def parse(text: str) -> float:
        try:
            v = float(text)
        except ValueError:
            v = math.nan
        if not least <= v <= most:
            raise argparse.ArgumentTypeError(f'must be within {least:g}-{most:g}, got {text}')
        return v
    return parse


def _bus_options(p: argparse.ArgumentParser) -> None:
    p.add_argument('--servo-config', default='', metavar='X',
                   help='servos.yaml, or a packaged name (phantomx); default: servos.yaml')
    p.add_argument('--port', default='/dev/ttyUSB0', metavar='P',
                   help='the servo bus (default: %(default)s)')


def add_parsers(sub: Any) -> None:
    """`robot scan|calibrate|check` as a subcommand of `hexapod` (cli._Subcommands)."""
    import textwrap
    text = 'bring-up of a robot on a stand: scan the bus, calibrate, check the legs'
    verbs = sub.add_parser('robot', None, help=text, description=textwrap.fill(
        f'{text}; over the servo port through dynamixel-sdk, no ROS (stop the driver first: one '
        f'program owns a port). Every command leaves the torque off. {DOC}', 90)).add_subparsers(
        dest='verb', required=True, metavar='VERB', help='scan, calibrate or check')
    p = verbs.add_parser('scan', help='every id: model, firmware, voltage, temperature, '
                         'errors; missing, unexpected, wrong ones named (exit 1)')
    _bus_options(p)
    p.add_argument('--ids', default='0-252', help='ids to ping, e.g. 1-18,30 '
                   '(default: %(default)s; a missing id costs a timeout)')
    p.set_defaults(func=cmd_scan)
    p = verbs.add_parser('calibrate', help='guided, torque off: directions and offsets '
                         'into a copy of the servo config')
    _bus_options(p)
    p.add_argument('-o', '--out', required=True, help='the calibrated copy (a new file)')
    p.add_argument('--yes', action='store_true', help='do not wait for Enter: read each '
                   'posture --hold s after its prompt')
    p.add_argument('--hold', type=_within(0, 600), default=10.0, metavar='S',
                   help='with --yes: s to set each posture (default: %(default)g)')
    p.add_argument('--robot-file', default='', help="default: the servo config's robot")
    p.set_defaults(func=cmd_calibrate)
    p = verbs.add_parser('check', help='legs in the air: each joint moved a few degrees, '
                         'its tracking error, load and direction (exit 1: a problem)')
    _bus_options(p)
    p.add_argument('--joints', help='e.g. lf_ctr,lf_fti (default: every joint)')
    p.add_argument('--amplitude', type=_within(0.5, 15), default=5.0, metavar='DEG')
    p.add_argument('--lift', type=_within(0, 45), default=20.0, metavar='DEG',
                   help='femurs raised by this from horizontal (default: %(default)g)')
    p.add_argument('--tolerance', type=_within(0.1, 15), default=2.0, metavar='DEG',
                   help='largest tracking error (default: %(default)g)')
    p.add_argument('--settle', type=_within(0.05, 5), default=0.3, metavar='S')
    p.add_argument('--ask', action='store_true', help='for the joints whose load cannot '
                   'tell their direction (TC), ask on standard input whether they turned '
                   'the right way')
    p.add_argument('--robot-file', default='', help="default: the servo config's robot")
    p.set_defaults(func=cmd_check)
