"""MJCF (MuJoCo) and URDF generated from robot.yaml; no MuJoCo import needed to generate.

Bodies: base_link (free joint) -> {leg}_coxa (TC, about z) -> {leg}_femur (CTr, about -y, so
+ lifts, eq. 3) -> {leg}_tibia (FTi, about -y, eq. 4) -> {leg}_foot (welded, foot sphere and
the force/torque sensor site {leg}_foot at the foot tip). The joint zeros and axes are those of
kinematics.py, so MuJoCo's kinematics and the paper's IK agree.
"""
from __future__ import annotations

from dataclasses import dataclass
import math
from typing import Dict, List, Optional, Tuple
import xml.etree.ElementTree as ET

import numpy as np

from .kinematics import hexapod_kinematics
from .robot import JOINT_NAMES, LEGS, load_robot, RobotParams, Segment, START_POSES
from .scenes import Box, make_scene, Scene


def _f(*v: float) -> str:
    return ' '.join(f'{x:.9g}' for x in v)


@dataclass(frozen=True)
class Inertial:
    """Mass (kg), centre of mass (m) and diagonal inertia (kg m^2) in the link frame."""

    mass: float
    com: Tuple[float, float, float]
    diag: Tuple[float, float, float]


def segment_inertial(seg: Segment) -> Inertial:
    """Solid cylinder along the link's x axis from 0 to its length."""
    m, r, L = seg.mass, seg.radius, seg.length
    return Inertial(m, (L / 2, 0.0, 0.0),
                    (m * r * r / 2, m * (3 * r * r + L * L) / 12, m * (3 * r * r + L * L) / 12))


def body_inertial(robot: RobotParams) -> Inertial:
    """Torso: solid cylinder of the hexagon's vertex radius and the body thickness."""
    m, r, h = robot.body_mass, robot.body_radius, robot.body_thickness
    ixx = m * (3 * r * r + h * h) / 12
    return Inertial(m, (0.0, 0.0, 0.0), (ixx, ixx, m * r * r / 2))


def standing_joint_angles(robot: RobotParams, pose: str = 'standing'
                          ) -> Dict[str, np.ndarray]:
    """IK of the standing (or, pose 'lying', the lying) foot positions, per leg."""
    kin = hexapod_kinematics(robot)
    out = {}
    for leg in LEGS:
        foot = robot.standing_foot(leg) if pose == 'standing' else robot.lying_foot(leg)
        res = kin[leg].ik(foot)
        if not bool(res.reachable):
            raise ValueError(f'{pose} posture of leg {leg} is not reachable: {res.reason()}')
        out[leg] = res.angles
    return out


def _quat_z(a: float) -> str:
    return _f(math.cos(a / 2), 0, 0, math.sin(a / 2))


def _inertial_el(parent: ET.Element, inertial: Inertial) -> None:
    ET.SubElement(parent, 'inertial', pos=_f(*inertial.com), mass=_f(inertial.mass),
                  diaginertia=_f(*inertial.diag))


ROBOT_CONTYPE, TERRAIN_CONAFFINITY = 1, 1   # robot geoms collide with terrain, not each other
# colours (r g b a) of the MJCF geoms and the URDF materials alike
COLOURS = {'torso': '0.2 0.4 0.7 1', 'leg': '0.25 0.3 0.35 1', 'foot': '0.1 0.1 0.1 1',
           'terrain': '0.6 0.45 0.3 1', 'ice': '0.75 0.9 1 1'}


def leg_segments(robot: RobotParams) -> Tuple[Tuple[str, Segment, str, str], ...]:
    """(link, segment, joint suffix, joint axis) of a leg, from the body out: coxa about z
    (TC), femur and tibia about -y (CTr, FTi; + lifts, eqs. 3-4). The MJCF and the URDF both
    build their chains from it."""
    return (('coxa', robot.coxa, 'tc', '0 0 1'), ('femur', robot.femur, 'ctr', '0 -1 0'),
            ('tibia', robot.tibia, 'fti', '0 -1 0'))


def build_mjcf(robot: Optional[RobotParams] = None, scene: str | Scene = 'flat') -> str:
    """Complete MJCF (robot + scene) as an XML string."""
    robot = robot or load_robot()
    if isinstance(scene, str):
        scene = make_scene(scene, {leg: tuple(robot.standing_foot(leg)[:2]) for leg in LEGS})
    root = ET.Element('mujoco', model=f'hexapod_{scene.name}')
    solref = _mjcf_header(root, robot)
    world = ET.SubElement(root, 'worldbody')
    _mjcf_terrain(world, robot, scene, solref)
    start = _start_pose(robot, scene)
    tilted = dict(quat=_f(*start['standing'][3:])) if scene.start_pitch or \
        scene.start_roll else {}
    base = ET.SubElement(world, 'body', name='base_link', pos=_f(*start['standing'][:3]),
                         **tilted)
    ET.SubElement(base, 'freejoint', name='base_free')
    _inertial_el(base, body_inertial(robot))
    ET.SubElement(base, 'geom', name='torso', type='cylinder',
                  size=_f(robot.body_radius, robot.body_thickness / 2), rgba=COLOURS['torso'])
    ET.SubElement(base, 'site', name='imu', pos='0 0 0', size='0.01')
    for leg in LEGS:
        _mjcf_leg(base, robot, leg)
    _mjcf_actuators_and_sensors(root, robot)
    keyframe = ET.SubElement(root, 'keyframe')
    for pose, key in START_POSES.items():
        angles = standing_joint_angles(robot, pose)
        joints = np.concatenate([angles[leg] for leg in LEGS])
        ET.SubElement(keyframe, 'key', name=key, qpos=_f(*start[pose], *joints),
                      ctrl=_f(*joints))
    ET.indent(root)
    return ET.tostring(root, encoding='unicode')


def _mjcf_header(root: ET.Element, robot: RobotParams) -> str:
    """compiler, options, defaults and assets; returns the contacts' solref."""
    sim = robot.sim
    ET.SubElement(root, 'compiler', angle='radian', inertiafromgeom='false', autolimits='true')
    ET.SubElement(root, 'option', timestep=_f(sim.get('timestep', 0.001)),
                  gravity=_f(0, 0, sim.get('gravity', -9.81)),
                  cone=str(sim.get('cone', 'elliptic')), impratio=_f(sim.get('impratio', 10)),
                  integrator=str(sim.get('integrator', 'implicitfast')))
    size = ET.SubElement(root, 'size')
    size.set('nkey', '1')
    default = ET.SubElement(root, 'default')
    solref = _f(*sim.get('contact_solref', (0.02, 1.0)))
    ET.SubElement(default, 'geom', contype=str(ROBOT_CONTYPE), conaffinity='0', condim='3',
                  friction=_f(*robot.foot_friction), solref=solref, rgba=COLOURS['leg'])
    s = robot.servo
    ET.SubElement(default, 'joint', damping=_f(s.damping), armature=_f(s.armature),
                  frictionloss=_f(s.frictionloss))
    ET.SubElement(default, 'position', kp=_f(s.kp), kv=_f(s.kv),
                  forcerange=_f(-s.torque_limit, s.torque_limit))
    asset = ET.SubElement(root, 'asset')
    ET.SubElement(asset, 'texture', name='grid', type='2d', builtin='checker', width='256',
                  height='256', rgb1='0.55 0.58 0.6', rgb2='0.45 0.48 0.5')
    ET.SubElement(asset, 'material', name='grid', texture='grid', texrepeat='10 10')
    return solref


def _mjcf_terrain(world: ET.Element, robot: RobotParams, scene: Scene, solref: str) -> None:
    """The light, the ground plane and the scene's boxes (they collide with the robot)."""
    ET.SubElement(world, 'light', pos='0 0 2', dir='0 0 -1', directional='true')
    terrain = dict(contype='0', conaffinity=str(TERRAIN_CONAFFINITY), condim='3',
                   friction=_f(*robot.foot_friction), solref=solref)
    ET.SubElement(world, 'geom', name='ground', type='plane', size='5 5 0.1', material='grid',
                  **terrain)
    for box in scene.boxes:
        own = terrain
        if box.friction:    # its own surface: above the feet's priority, so it is the one
            own = dict(terrain, friction=_f(box.friction, *robot.foot_friction[1:]),
                       priority='2')
        ET.SubElement(world, 'geom', name=box.name, type='box', pos=_f(*box.pos),
                      size=_f(*box.half_size),
                      quat=_f(*box.quat()),
                      rgba=COLOURS['ice' if box.friction else 'terrain'], **own)


def _start_pose(robot: RobotParams, scene: Scene) -> Dict[str, Tuple[float, ...]]:
    """The torso's start (x y z, w x y z) per start pose: standing on the terrain, or lying on
    its belly, each foot on the ground above its foothold; parallel to the terrain under it
    (the scene's start tilt, R = Ry(pitch) Rx(roll)), at its height along the terrain's
    normal above the point under the torso's centre (the feet, in the torso's frame as on
    flat ground, then lie on the tilted plane)."""
    if not (scene.start_pitch or scene.start_roll):     # upright: the flat ground's numbers
        return dict(standing=(0, 0, robot.standing_body_height + scene.start_height, 1, 0, 0, 0),
                    lying=(0, 0, robot.lying_body_height + scene.start_height + 1e-4,
                           1, 0, 0, 0))
    q = Box('start', (0.0, 0.0, 0.0), (0.0, 0.0, 0.0), scene.start_pitch,
            scene.start_roll).quat()
    w, x, y, z = q
    normal = (2 * (x * z + w * y), 2 * (y * z - w * x), 1 - 2 * (x * x + y * y))   # R e_z
    out = {}
    for pose, height in (('standing', robot.standing_body_height),
                         ('lying', robot.lying_body_height + 1e-4)):
        out[pose] = (height * normal[0], height * normal[1],
                     scene.start_height + height * normal[2], *q)
    return out


def _mjcf_leg(base: ET.Element, robot: RobotParams, leg: str) -> None:
    """One leg's chain of bodies, joints and capsules, and its foot: welded to the tibia at
    its tip, the foot sphere and the force/torque site, z along the tibia toward the knee."""
    parent = base
    prev_len = None
    for link, seg, joint, axis in leg_segments(robot):
        attrs = dict(name=f'{leg}_{link}')
        if prev_len is None:
            attrs.update(pos=_f(*robot.mount_position(leg)),
                         quat=_quat_z(robot.mount_angles[leg]))
        else:
            attrs.update(pos=_f(prev_len, 0, 0))
        body = ET.SubElement(parent, 'body', **attrs)
        lim = robot.limits[joint]
        ET.SubElement(body, 'joint', name=f'{leg}_{joint}', axis=axis,
                      range=_f(lim.lower, lim.upper))
        _inertial_el(body, segment_inertial(seg))
        ET.SubElement(body, 'geom', name=f'{leg}_{link}_geom', type='capsule',
                      fromto=_f(0, 0, 0, seg.length, 0, 0), size=_f(seg.radius))
        parent, prev_len = body, seg.length
    foot = ET.SubElement(parent, 'body', name=f'{leg}_foot', pos=_f(prev_len, 0, 0),
                         quat=_f(math.cos(-math.pi / 4), 0, math.sin(-math.pi / 4), 0))
    ET.SubElement(foot, 'geom', name=f'{leg}_foot_geom', type='sphere',
                  size=_f(robot.foot_radius), condim=str(robot.sim.get('foot_condim', 3)),
                  priority='1', rgba=COLOURS['foot'])
    ET.SubElement(foot, 'site', name=f'{leg}_foot', size='0.005')


def _mjcf_actuators_and_sensors(root: ET.Element, robot: RobotParams) -> None:
    """A position servo per joint; per foot a force and a torque sensor; the IMU's."""
    actuator = ET.SubElement(root, 'actuator')
    for name in JOINT_NAMES:
        leg, j = name.split('_')
        lim = robot.limits[j]
        ET.SubElement(actuator, 'position', name=f'{name}_servo', joint=name,
                      ctrlrange=_f(lim.lower, lim.upper))
    sensor = ET.SubElement(root, 'sensor')
    for leg in LEGS:
        ET.SubElement(sensor, 'force', name=f'{leg}_foot_force', site=f'{leg}_foot')
        ET.SubElement(sensor, 'torque', name=f'{leg}_foot_torque', site=f'{leg}_foot')
    ET.SubElement(sensor, 'accelerometer', name='imu_accel', site='imu')
    ET.SubElement(sensor, 'gyro', name='imu_gyro', site='imu')
    ET.SubElement(sensor, 'framequat', name='imu_quat', objtype='site', objname='imu')


def _urdf_link(root: ET.Element, name: str, inertial: Optional[Inertial],
               visual: Optional[List[str]] = None, colour: str = 'leg') -> None:
    """A URDF link: its inertial, and its visual and collision geometry alike (visual: xyz,
    rpy, shape and its 'key=value' sizes)."""
    el = ET.SubElement(root, 'link', name=name)
    if inertial is not None:
        i = ET.SubElement(el, 'inertial')
        ET.SubElement(i, 'origin', xyz=_f(*inertial.com), rpy='0 0 0')
        ET.SubElement(i, 'mass', value=_f(inertial.mass))
        ixx, iyy, izz = inertial.diag
        ET.SubElement(i, 'inertia', ixx=_f(ixx), iyy=_f(iyy), izz=_f(izz),
                      ixy='0', ixz='0', iyz='0')
    if visual is not None:
        for tag in ('visual', 'collision'):
            v = ET.SubElement(el, tag)
            ET.SubElement(v, 'origin', xyz=visual[0], rpy=visual[1])
            g = ET.SubElement(v, 'geometry')
            ET.SubElement(g, visual[2], **dict(kv.split('=') for kv in visual[3:]))
            if tag == 'visual':
                ET.SubElement(v, 'material', name=colour)


def _urdf_joint(root: ET.Element, robot: RobotParams, name: str, jtype: str, parent: str,
                child: str, xyz: str, rpy: str, axis: Optional[str] = None,
                limit: Optional[Tuple[float, float]] = None) -> None:
    """A URDF joint; a limited one has the servo's effort, damping and friction."""
    el = ET.SubElement(root, 'joint', name=name, type=jtype)
    ET.SubElement(el, 'parent', link=parent)
    ET.SubElement(el, 'child', link=child)
    ET.SubElement(el, 'origin', xyz=xyz, rpy=rpy)
    if axis is not None:
        ET.SubElement(el, 'axis', xyz=axis)
    if limit is not None:
        ET.SubElement(el, 'limit', lower=_f(limit[0]), upper=_f(limit[1]),
                      effort=_f(robot.servo.torque_limit), velocity='6.0')
        ET.SubElement(el, 'dynamics', damping=_f(robot.servo.damping),
                      friction=_f(robot.servo.frictionloss))


def build_urdf(robot: Optional[RobotParams] = None) -> str:
    """URDF of the robot (for robot_state_publisher, RViz, Foxglove)."""
    robot = robot or load_robot()
    root = ET.Element('robot', name='hexapod')

    for colour, rgba in COLOURS.items():
        if colour != 'terrain':
            ET.SubElement(ET.SubElement(root, 'material', name=colour), 'color', rgba=rgba)

    _urdf_link(root, 'base_link', body_inertial(robot),
               ['0 0 0', '0 0 0', 'cylinder', f'radius={robot.body_radius:.9g}',
                f'length={robot.body_thickness:.9g}'], 'torso')
    for leg in LEGS:
        parent, origin, rpy = 'base_link', _f(*robot.mount_position(leg)), _f(
            0, 0, robot.mount_angles[leg])
        for name, seg, j, axis in leg_segments(robot):
            child = f'{leg}_{name}'
            _urdf_link(root, child, segment_inertial(seg),
                       [_f(seg.length / 2, 0, 0), _f(0, math.pi / 2, 0), 'cylinder',
                        f'radius={seg.radius:.9g}', f'length={seg.length:.9g}'])
            lim = robot.limits[j]
            _urdf_joint(root, robot, f'{leg}_{j}', 'revolute', parent, child, origin, rpy,
                        axis, (lim.lower, lim.upper))
            parent, origin, rpy = child, _f(seg.length, 0, 0), '0 0 0'
        _urdf_link(root, f'{leg}_foot', None,
                   ['0 0 0', '0 0 0', 'sphere', f'radius={robot.foot_radius:.9g}'], 'foot')
        _urdf_joint(root, robot, f'{leg}_foot_joint', 'fixed', parent, f'{leg}_foot', origin,
                    _f(0, -math.pi / 2, 0))
    ET.indent(root)
    return '<?xml version="1.0"?>\n' + ET.tostring(root, encoding='unicode')
