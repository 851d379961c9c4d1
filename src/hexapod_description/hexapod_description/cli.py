"""Print or export the generated MJCF / URDF, or open a scene in the MuJoCo viewer.

    ros2 run hexapod_description hexapod_description mjcf --scene paper_blocks -o scene.xml
    python -m hexapod_description.cli urdf -o hexapod.urdf
    python -m hexapod_description.cli view --scene rough:seed=3,max_height=0.03
"""
import argparse
import os
from pathlib import Path
import sys
from typing import List, Optional

from .mjcf import build_mjcf, build_urdf
from .robot import load_robot
from .scenes import SCENES


def main(argv: Optional[List[str]] = None) -> int:
    parser = argparse.ArgumentParser(prog='hexapod_description', description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument('--robot', help='robot parameter YAML (default: the packaged one)')
    sub = parser.add_subparsers(dest='cmd', required=True)
    for name in ('mjcf', 'urdf', 'view'):
        p = sub.add_parser(name)
        if name != 'urdf':
            p.add_argument('--scene', default='flat',
                           help=f'scene spec, name[:key=value,...]; names: {", ".join(SCENES)}')
        if name != 'view':
            p.add_argument('-o', '--output', help='write to this file instead of stdout')
    args = parser.parse_args(argv)
    try:
        robot = load_robot(args.robot)
        if args.cmd == 'urdf':
            text = build_urdf(robot)
        else:
            text = build_mjcf(robot, args.scene)
    except (ValueError, FileNotFoundError) as e:
        print(f'hexapod_description: error: {e}', file=sys.stderr)
        return 2
    if args.cmd == 'view':
        if not os.environ.get('DISPLAY') and not os.environ.get('WAYLAND_DISPLAY'):
            print('hexapod_description: no display (DISPLAY unset); use "mjcf -o" and open the '
                  'file elsewhere', file=sys.stderr)
            return 2
        import mujoco
        import mujoco.viewer
        model = mujoco.MjModel.from_xml_string(text)
        data = mujoco.MjData(model)
        mujoco.mj_resetDataKeyframe(model, data, 0)
        mujoco.viewer.launch(model, data)
        return 0
    if args.output:
        Path(args.output).write_text(text)
    else:
        sys.stdout.write(text)
    return 0


if __name__ == '__main__':
    sys.exit(main())
