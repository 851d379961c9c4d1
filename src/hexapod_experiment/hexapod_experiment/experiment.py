"""Experiment configuration (one YAML per experiment), validated with errors that name the bad
key; no ROS.

    name: case4_blocks
    scene: paper_blocks          # scene spec of hexapod_description.scenes, or an .xml path
    duration: 30.0               # sim seconds
    seed: 0                      # for random scenes (rough, blocks) unless the scene spec sets it
    driver: sim                  # sim (the MuJoCo bridge) | dynamixel (real robot driver)
    mode: lockstep               # lockstep | realtime
    control_rate: 20.0           # Hz
    physics_dt: 0.001            # s
    gait: {gait: tripod, swing_period: 1.0, stance_period: 1.0, step_height: 0.06,
           stroke: 0.015, start_time: 0.5}
    legs: {adaptive: true, omega_n: 300.0, zeta: 0.7, force_threshold: 1.0}
    bridge: {lockstep_timeout: 1.0}            # extra sim_bridge parameters
    dynamixel: {port: /dev/ttyUSB0, sensor_port: /dev/ttyACM0}   # or {emulate: true}
    record: {topics: all}                      # or a list of topic names
    namespace: /robot1           # the graph's ROS namespace (default: the root); bags keep
                                 # the robot's names (/joint_states), custom_data the namespace
    live_parameters: false       # true: the nodes' parameters may be changed during the run
                                 # (each change recorded and reported); false: refused
    route: [[0.5, 0], [0.5, 0.5], [0, 0.5, 3.14]]   # waypoints x, y[, yaw] in odom the goal
                                 # follower walks in order (docs/navigation.md)
    driven: false                # true: a user drives it (docs/driving.md): /cmd_vel
                                 # (TwistStamped; `driven: Twist` for geometry_msgs/Twist),
                                 # /cmd_body_pose, /stand_up, /sit_down and the planner's
                                 # gait from any publisher, recorded and reported; needs
                                 # mode: realtime, implies live_parameters
"""
from __future__ import annotations

from dataclasses import dataclass, field
import math
from pathlib import Path
import re
from typing import Any, Callable, Dict, List, Mapping, Optional, Tuple, TypeVar, Union

from hexapod_description.parameters import check_values, CONTROL_RATE, defaults
from hexapod_description.parameters import MAX_DURATION, Param
from hexapod_description.robot import LEGS, load_robot, physics_substeps, START_POSES
from hexapod_description.scenes import make_scene
from hexapod_gait_planner.parameters import GAIT_PARAMETERS, gait_params
from hexapod_gait_planner.parameters import GUARD_PARAMETERS, guard_params
from hexapod_gait_planner.parameters import check_posture, POSTURE_PARAMETERS
from hexapod_interface.topics import check_namespace, graph_types as interface_types
from hexapod_leg_controller.parameters import LEG_PARAMETERS, leg_params
from hexapod_navigation.follower import FollowerParams
from hexapod_navigation.route import parse_route
from hexapod_sim_bridge.parameters import BRIDGE_PARAMETERS, MODES, PHYSICS_DT
from hexapod_sim_bridge.parameters import REALISM_PARAMETERS
from hexapod_sim_bridge.realism import check_ranges, check_world, draw_world, Realism
from hexapod_state_estimation.parameters import ESTIMATOR_PARAMETERS
import yaml

# the node parameters each section sets: the nodes declare exactly these, with these bounds
SECTIONS: Dict[str, Tuple[Param, ...]] = {'gait': GAIT_PARAMETERS, 'legs': LEG_PARAMETERS,
                                          'posture': POSTURE_PARAMETERS,
                                          'guard': GUARD_PARAMETERS,
                                          'realism': REALISM_PARAMETERS,
                                          'estimator': ESTIMATOR_PARAMETERS,
                                          # start_pose: the experiment's own key, which
                                          # the bridge and the planner both take
                                          'bridge': tuple(p for p in BRIDGE_PARAMETERS
                                                          if p.name != 'start_pose')}
# top-level numbers: the nodes' own bounds, and a run of at most a day
DURATION = Param('duration', 30.0, 'sim seconds', (1e-3, MAX_DURATION))
TOP_NUMBERS = (DURATION, CONTROL_RATE, PHYSICS_DT)
DYNAMIXEL_KEYS = {'port': str, 'sensor_port': str, 'emulate': bool, 'servo_config': str}
TOP_KEYS = {'name', 'scene', 'duration', 'seed', 'driver', 'mode', 'control_rate',
            'physics_dt', 'gait', 'legs', 'posture', 'guard', 'bridge', 'dynamixel', 'record',
            'description', 'namespace', 'live_parameters', 'start_pose', 'realism',
            'realism_world', 'driven', 'route', 'estimator'}
DRIVERS = ('sim', 'dynamixel')
# `driven:` -> the /cmd_vel type the planner takes (true: TwistStamped, as `hexapod teleop`
# and teleop_twist_keyboard's stamped:=true send it)
DRIVEN = {True: 'TwistStamped', 'TwistStamped': 'TwistStamped', 'Twist': 'Twist'}
TABLE1 = tuple(f'case{i}' for i in range(1, 6))     # the paper's five configurations


class ConfigError(ValueError):
    """A malformed experiment config; the message names the key."""


@dataclass
class Experiment:
    name: str
    scene: str = 'paper_blocks'
    duration: float = 30.0
    seed: int = 0
    driver: str = 'sim'
    mode: str = 'lockstep'
    control_rate: float = 20.0
    physics_dt: float = 0.001
    gait: Dict[str, Any] = field(default_factory=dict)
    legs: Dict[str, Any] = field(default_factory=dict)
    posture: Dict[str, Any] = field(default_factory=dict)     # beyond the paper; off if empty
    guard: Dict[str, Any] = field(default_factory=dict)       # beyond the paper; off if empty
    realism: Dict[str, Any] = field(default_factory=dict)     # a less ideal robot (sim only)
    # a randomised world: realism parameter -> (low, high), drawn per seed (realism_values)
    realism_ranges: Dict[str, Tuple[float, float]] = field(default_factory=dict)
    bridge: Dict[str, Any] = field(default_factory=dict)
    estimator: Dict[str, Any] = field(default_factory=dict)   # the odometry's; {} : defaults
    dynamixel: Dict[str, Any] = field(default_factory=dict)
    record_topics: Optional[List[str]] = None     # None: all
    description: str = ''
    namespace: str = ''       # the graph's ROS namespace ('' : the root), e.g. /robot1
    live_parameters: bool = False   # true: the nodes' parameters may change during the run
    start_pose: str = 'standing'    # or lying (START_POSES)
    driven: str = ''          # '' : not; else the /cmd_vel type a user drives it with (DRIVEN)
    # waypoints [x, y] or [x, y, yaw] in odom, walked in order by the goal follower
    route: List[List[float]] = field(default_factory=list)
    source: Optional[str] = None

    @property
    def simulated(self) -> bool:
        """The driver is the simulator (the MuJoCo bridge), not a robot's."""
        return self.driver == 'sim'

    @property
    def lockstep_sim(self) -> bool:
        """A lockstep simulation: the bridge advances only once the graph answered a tick."""
        return self.simulated and self.mode == 'lockstep'

    @property
    def posture_control(self) -> bool:
        return bool(self.posture.get('posture_control', False))

    @property
    def tip_over_guard(self) -> bool:
        return bool(self.guard.get('tip_over_guard', False))

    @property
    def planner_reports(self) -> bool:
        """The planner publishes its status on /diagnostics (a driven run's offers stand-up
        and sit-down, and reports)."""
        return self.body_inputs or self.start_pose != 'standing' or bool(self.driven)

    @property
    def body_inputs(self) -> bool:
        """The planner listens to the IMU (and reports on /diagnostics): posture control or
        the tip-over guard."""
        return self.posture_control or self.tip_over_guard

    def realism_values(self) -> Dict[str, Any]:
        """The realism the bridge applies: the fixed values and this seed's draw of the
        ranges (realism.draw_world: the same seed, the same world)."""
        return {**self.realism, **draw_world(self.realism_ranges, self.seed, self.physics_dt)}

    def scene_spec(self) -> str:
        """The scene with the experiment's seed applied to random scenes."""
        from hexapod_description.scenes import SCENES, scene_parameters
        family = self.scene.partition(':')[0]
        if family in SCENES and 'seed' in scene_parameters(family) and \
                'seed=' not in self.scene:
            sep = ',' if ':' in self.scene else ':'
            return f'{self.scene}{sep}seed={self.seed}'
        return self.scene

    def to_dict(self) -> Dict[str, Any]:
        return dict(name=self.name, scene=self.scene, duration=self.duration, seed=self.seed,
                    driver=self.driver, mode=self.mode, control_rate=self.control_rate,
                    physics_dt=self.physics_dt, gait=dict(self.gait), legs=dict(self.legs),
                    **({'posture': dict(self.posture)} if self.posture else {}),
                    **({'guard': dict(self.guard)} if self.guard else {}),
                    **({'estimator': dict(self.estimator)} if self.estimator else {}),
                    **({'realism': {**self.realism, **{k: list(v) for k, v in
                                                       self.realism_ranges.items()}}}
                       if self.realism or self.realism_ranges else {}),
                    # the world drawn for this seed: the record of what ran (checked on load)
                    **({'realism_world': draw_world(self.realism_ranges, self.seed,
                                                    self.physics_dt)}
                       if self.realism_ranges else {}),
                    bridge=dict(self.bridge), dynamixel=dict(self.dynamixel),
                    record=dict(topics=self.record_topics or 'all'),
                    description=self.description,
                    **({'namespace': self.namespace} if self.namespace else {}),
                    **({'live_parameters': True} if self.live_parameters else {}),
                    **({'start_pose': self.start_pose} if self.start_pose != 'standing'
                       else {}),
                    **({'driven': True if self.driven == DRIVEN[True] else self.driven}
                       if self.driven else {}),
                    **({'route': [list(w) for w in self.route]} if self.route else {}))


def _typed(where: str, key: str, value: Any, kind: type) -> Any:
    if kind is float:
        if isinstance(value, bool) or not isinstance(value, (int, float)) or \
                not math.isfinite(value):
            raise ConfigError(f'{where}{key}: must be a finite number, got {value!r}')
        return float(value)
    if kind is bool:
        if not isinstance(value, bool):
            raise ConfigError(f'{where}{key}: must be true or false, got {value!r}')
        return value
    if kind is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise ConfigError(f'{where}{key}: must be an integer, got {value!r}')
        return value
    if not isinstance(value, str) or not value:
        raise ConfigError(f'{where}{key}: must be a non-empty string, got {value!r}')
    return value


def _section(data: Mapping[str, Any], name: str, keys: Mapping[str, type]) -> Dict[str, Any]:
    sec = data.get(name) or {}
    if not isinstance(sec, Mapping):
        raise ConfigError(f'{name}: must be a mapping, got {type(sec).__name__}')
    out = {}
    for k, v in sec.items():
        if k not in keys:
            raise ConfigError(f'{name}.{k}: unknown key; known keys: {", ".join(sorted(keys))}')
        out[k] = _typed(f'{name}.', k, v, keys[k])
    return out


def _params_section(data: Mapping[str, Any], name: str) -> Dict[str, Any]:
    sec = data.get(name) or {}
    if not isinstance(sec, Mapping):
        raise ConfigError(f'{name}: must be a mapping, got {type(sec).__name__}')
    try:
        return check_values(SECTIONS[name], sec)
    except ValueError as e:
        raise ConfigError(f'{name}.{e}') from None


def _realism_section(data: Mapping[str, Any], exp: Experiment) -> None:
    """realism: each key a value, or a range [low, high] drawn per seed (a randomised world);
    realism_world, when given (a bag's config), must be this seed's draw."""
    sec = data.get('realism') or {}
    if not isinstance(sec, Mapping):
        raise ConfigError(f'realism: must be a mapping, got {type(sec).__name__}')
    fixed = {k: v for k, v in sec.items() if not isinstance(v, (list, tuple))}
    try:
        exp.realism = check_values(REALISM_PARAMETERS, fixed)
        exp.realism_ranges = check_ranges({k: v for k, v in sec.items() if k not in fixed})
    except ValueError as e:
        raise ConfigError(f'realism.{e}') from None


def _check_realism(exp: Experiment) -> None:
    """The realism section's constraints (realism.check_world, at the worst of its ranges),
    the simulator only."""
    if (exp.realism or exp.realism_ranges) and not exp.simulated:
        raise ValueError('the simulator applies it; a robot is as real as it is')
    check_world(Realism(**exp.realism), exp.realism_ranges, exp.duration, exp.physics_dt,
                load_robot())


def _check_world_record(data: Mapping[str, Any], exp: Experiment) -> None:
    recorded = data.get('realism_world')
    if recorded is None:
        return
    drawn = draw_world(exp.realism_ranges, exp.seed, exp.physics_dt)
    if not isinstance(recorded, Mapping) or set(recorded) != set(drawn) or any(
            not isinstance(recorded[k], (int, float)) or
            not math.isclose(recorded[k], v, rel_tol=1e-12, abs_tol=1e-12)
            for k, v in drawn.items()):
        raise ConfigError(f'realism_world: {recorded!r} is not the world seed {exp.seed} '
                          f'draws from the realism ranges ({drawn}); drop realism_world to '
                          'draw it again')


def _check_scene(exp: Experiment) -> None:
    """The scene as the bridge will build it: an MJCF file that is one (well-formed XML with
    a <mujoco> root; MuJoCo itself is not imported here), or a spec whose family builds with
    its parameters on the robot's standing feet (every family checks its own bounds)."""
    if exp.scene.endswith('.xml'):
        _check_mjcf(Path(exp.scene))
        return
    try:
        robot = load_robot()
        make_scene(exp.scene_spec(), {leg: tuple(robot.standing_foot(leg)[:2])
                                      for leg in LEGS})
    except ValueError as e:
        raise ConfigError(f'scene: {e}') from None


def _check_mjcf(path: Path) -> None:
    import xml.etree.ElementTree as ET
    if not path.is_file():
        raise ConfigError(f'scene: MJCF file not found: {path}')
    try:
        root = ET.parse(path).getroot()
    except (ET.ParseError, UnicodeDecodeError, OSError) as e:
        raise ConfigError(f'scene: {path} is not an MJCF file (not well-formed XML: {e})') \
            from None
    if root.tag != 'mujoco':
        raise ConfigError(f'scene: {path} is not an MJCF file (its root is <{root.tag}>, not '
                          '<mujoco>)')


# a run's name names its bag directory: one path component of portable characters
_NAME = re.compile(r'[A-Za-z0-9][A-Za-z0-9._+-]{0,99}')
SEED_RANGE = (0, 2**63 - 1)        # a ROS int64; exact (never a float) on its way to a scene


def check_name(name: str) -> str:
    """An experiment's name, usable as a directory name (ConfigError naming the key)."""
    if not _NAME.fullmatch(name):
        raise ConfigError(f'name: {name[:60]!r}{"..." if len(name) > 60 else ""} is not a '
                          'run name: 1 to 100 letters, digits and . _ + -, starting with a '
                          'letter or digit (it names the bag directory)')
    return name


def parse_experiment(data: Any, source: Optional[str] = None) -> Experiment:
    """An Experiment from a config mapping, checked as the nodes would check it; ConfigError
    naming the first bad key."""
    if not isinstance(data, Mapping):
        raise ConfigError('the config must be a YAML mapping')
    for k in data:
        if k not in TOP_KEYS:
            raise ConfigError(f'{k}: unknown key; known keys: {", ".join(sorted(TOP_KEYS))}')
    if 'name' not in data:
        raise ConfigError('name: missing')
    exp = Experiment(name=check_name(_typed('', 'name', data['name'], str)), source=source)
    _top_level(data, exp)
    _sections(data, exp)
    _check_world_record(data, exp)
    _check_scene(exp)
    _dynamixel(data, exp)
    exp.record_topics = _record_topics(data, exp)
    if 'route' in data:
        try:      # each leg within the follower's reach (its default max_goal_distance)
            route = parse_route(data['route'], FollowerParams().max_goal_distance)
        except ValueError as e:
            raise ConfigError(str(e)) from None
        exp.route = [w.as_list() for w in route]
    return exp


def _top_level(data: Mapping[str, Any], exp: Experiment) -> None:
    """The top-level keys but the sections (SECTIONS, dynamixel, record)."""
    for key in ('scene', 'driver', 'mode', 'start_pose'):
        if key in data:
            setattr(exp, key, _typed('', key, data[key], str))
    if exp.start_pose not in START_POSES:
        raise ConfigError(f'start_pose: must be one of {", ".join(START_POSES)}, got '
                          f'{exp.start_pose!r}')
    if 'live_parameters' in data:
        exp.live_parameters = _typed('', 'live_parameters', data['live_parameters'], bool)
    if data.get('description'):
        exp.description = _typed('', 'description', data['description'], str)
    if 'namespace' in data:
        try:
            exp.namespace = check_namespace(_typed('', 'namespace', data['namespace'], str))
        except ValueError as e:
            raise ConfigError(f'namespace: {e}') from None
    for param in TOP_NUMBERS:
        if param.name in data:
            try:
                setattr(exp, param.name, param.check(data[param.name]))
            except ValueError as e:
                raise ConfigError(str(e)) from None
    try:
        physics_substeps(1.0 / exp.control_rate, exp.physics_dt)
    except ValueError as e:
        raise ConfigError(f'control_rate: {e}') from None
    if 'seed' in data:
        exp.seed = _typed('', 'seed', data['seed'], int)
        if not SEED_RANGE[0] <= exp.seed <= SEED_RANGE[1]:
            raise ConfigError(f'seed: must be an integer in [0, 2^63 - 1], got {exp.seed}')
    for key, known in (('driver', DRIVERS), ('mode', MODES)):
        if getattr(exp, key) not in known:
            raise ConfigError(f'{key}: must be one of {", ".join(known)}, got '
                              f'{getattr(exp, key)!r}')
    _driven(data, exp)


def _driven(data: Mapping[str, Any], exp: Experiment) -> None:
    """driven: false, true (TwistStamped), TwistStamped or Twist; a driven run is real
    time and live (its gait is the planner's parameter)."""
    value = data.get('driven', False)
    if value is False:
        return
    if value is True or (isinstance(value, str) and value in DRIVEN):
        exp.driven = DRIVEN[value]
    else:
        raise ConfigError(f'driven: must be true, false, TwistStamped or Twist (the /cmd_vel '
                          f'type), got {value!r}')
    if exp.mode != 'realtime':
        raise ConfigError('driven: a user drives a run in wall-clock time; set mode: realtime '
                          '(hexapod drive does)')
    if data.get('live_parameters') is False:
        raise ConfigError('live_parameters: a driven run takes gait changes (the planner\'s '
                          'gait parameter); it cannot be false with driven')
    exp.live_parameters = True


# the constraints between the parameters of a section, as its node checks them
SECTION_CHECKS: Dict[str, Callable[[Experiment], Any]] = {
    'gait': lambda exp: gait_params(exp.gait),
    'legs': lambda exp: leg_params(exp.legs, 1.0 / exp.control_rate),
    'posture': lambda exp: check_posture(exp.posture),
    'guard': lambda exp: guard_params(exp.guard),
    'realism': _check_realism,
}


def _sections(data: Mapping[str, Any], exp: Experiment) -> None:
    """The node parameters' sections (SECTIONS), each value checked by its Param, then the
    constraints between them (SECTION_CHECKS)."""
    for name in SECTIONS:
        if name == 'realism':
            _realism_section(data, exp)
        else:
            setattr(exp, name, _params_section(data, name))
    for name, check in SECTION_CHECKS.items():
        try:
            check(exp)
        except ValueError as e:
            raise ConfigError(f'{name}: {e}') from None


def _dynamixel(data: Mapping[str, Any], exp: Experiment) -> None:
    """The dynamixel section, and what the real driver cannot do."""
    exp.dynamixel = _section(data, 'dynamixel', DYNAMIXEL_KEYS)
    if exp.simulated:
        return
    if exp.start_pose != 'standing':
        raise ConfigError('start_pose: lying is for the sim driver (a robot, and the '
                          'Dynamixel emulator, start where they are: standing)')
    if exp.mode != 'realtime':
        raise ConfigError('mode: the dynamixel driver runs in real time; set mode: realtime')
    if not exp.dynamixel.get('emulate') and not exp.dynamixel.get('port'):
        raise ConfigError('dynamixel.port: required unless dynamixel.emulate is true')
    _check_capabilities(exp)


def _check_capabilities(exp: Experiment) -> None:
    """Refused at load: what the experiment needs that the robot lacks (its servo config's
    capabilities: the reflexes need a foot force, the body behaviours an IMU)."""
    from hexapod_dynamixel.units import load_servo_config
    try:
        caps = load_servo_config(exp.dynamixel.get('servo_config', '')).capabilities
    except (OSError, ValueError) as e:
        raise ConfigError(f'dynamixel.servo_config: {e}') from None
    needs = {}
    if exp.legs.get('adaptive', defaults(LEG_PARAMETERS)['adaptive']):
        needs['foot_force'] = 'legs.adaptive: the early touchdown and the impedance'
    if exp.body_inputs:
        needs['imu'] = 'posture.posture_control or guard.tip_over_guard'
    missing = caps.missing(needs)
    if missing:
        raise ConfigError(f'dynamixel.servo_config: the robot lacks {", ".join(missing)}')


def _record_topics(data: Mapping[str, Any], exp: Experiment) -> Optional[List[str]]:
    """record.topics: None for all, else the listed topics of this graph."""
    record = data.get('record') or {}
    if not isinstance(record, Mapping) or set(record) - {'topics'}:
        raise ConfigError('record: must be a mapping with the key topics')
    topics = record.get('topics', 'all')
    if topics == 'all':
        return None
    if not isinstance(topics, list) or not all(
            isinstance(t, str) and t.startswith('/') for t in topics):
        raise ConfigError('record.topics: must be "all" or a list of topic names '
                          '(starting with /)')
    known = interface_types(exp.simulated)
    unknown = [t for t in topics if t not in known]
    if unknown:
        raise ConfigError(f'record.topics: {", ".join(unknown)} not a topic of this graph; '
                          f'its topics: {", ".join(sorted(known))}')
    if not topics:
        raise ConfigError('record.topics: an empty list records nothing; give "all" or '
                          'the topics to record')
    if len(set(topics)) != len(topics):
        raise ConfigError('record.topics: a topic is listed twice')
    return list(topics)


T = TypeVar('T')


class UniqueKeyLoader(yaml.SafeLoader):
    """yaml.SafeLoader that refuses a key given twice in one mapping (YAML lets the last one
    win silently: a config would then run another experiment than the one it reads as)."""

    def construct_mapping(self, node: yaml.MappingNode, deep: bool = False) -> dict:
        seen = set()
        for key_node, _ in node.value:
            key = self.construct_object(key_node, deep=deep)
            if key in seen:
                raise yaml.constructor.ConstructorError(
                    None, None, f'key {key!r} given twice', key_node.start_mark)
            seen.add(key)
        return super().construct_mapping(node, deep)


# YAML 1.2's floats: PyYAML's (YAML 1.1) need a dot and a signed exponent, so that 1.0e300 and
# 1e3 were strings, refused as "got '1.0e300'" instead of for their range
UniqueKeyLoader.add_implicit_resolver(
    'tag:yaml.org,2002:float',
    re.compile(r'^[-+]?(\.[0-9]+|[0-9]+(\.[0-9]*)?)([eE][-+]?[0-9]+)?$'),
    list('-+.0123456789'))


def load_config(path: Union[str, Path], parse: Callable[[Any], T],
                what: str = 'config file') -> T:
    """Read a YAML file and parse it; every ConfigError names the file."""
    p = Path(path)
    if not p.is_file():
        raise ConfigError(f'{what} not found: {p}')
    try:
        data = yaml.load(p.read_text(encoding='utf-8'), UniqueKeyLoader)
    except UnicodeDecodeError:
        raise ConfigError(f'{p}: not a text file (UTF-8 YAML expected)') from None
    except yaml.YAMLError as e:
        raise ConfigError(f'{p}: not valid YAML: {e}') from None
    try:
        return parse(data)
    except ConfigError as e:
        raise ConfigError(f'{p}: {e}') from None


def load_experiment(path: Union[str, Path]) -> Experiment:
    return load_config(path, lambda data: parse_experiment(data, str(path)))


def recorded_experiment(info: Mapping[str, Any], bag: Any, required: bool = True
                        ) -> Optional[Experiment]:
    """The experiment a bag recorded: its config in the bag's custom_data (`info` from
    bag.bag_info). Without one: ValueError, or None when not `required`."""
    config = (info.get('custom_data') or {}).get('config')
    if not config:
        if required:
            raise ValueError(f'{bag}: no experiment config stored in the bag')
        return None
    return parse_experiment(yaml.safe_load(config))


def share_directory(package: str, relative: str, source_file: str) -> Path:
    """`relative` in an installed package's share directory, or beside the package's source
    (`source_file`, a module of it) when it is run from the source tree."""
    try:
        from ament_index_python.packages import get_package_share_directory
        return Path(get_package_share_directory(package)) / relative
    except (ImportError, LookupError, ValueError):
        return Path(source_file).resolve().parents[1] / relative


def experiments_dir() -> Path:
    """Where the shipped experiments are (config/experiments of this package)."""
    return share_directory('hexapod_experiment', 'config/experiments', __file__)


def shipped_file(name: Union[str, Path], directory: Path) -> Path:
    """A YAML file, or the name of a shipped one (<directory>/<name>.yaml); ConfigError
    naming both when neither exists."""
    p = Path(name)
    if p.is_file():
        return p
    shipped = Path(directory) / f'{name}.yaml'
    if shipped.is_file():
        return shipped
    raise ConfigError(f'config file not found: {name} (nor {shipped})')


def shipped_names(directory: Path) -> List[str]:
    """The names of the shipped configs in `directory`."""
    return sorted(f.stem for f in Path(directory).glob('*.yaml'))


def resolve_experiment(name: Union[str, Path]) -> Path:
    """An experiment YAML, or a shipped experiment's name (case1..case5, ...)."""
    return shipped_file(name, experiments_dir())
