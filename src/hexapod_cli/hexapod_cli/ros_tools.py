"""What `ros2 topic`, `ros2 param`, `ros2 service` and `ros2 node` give, for a venv without a
system ROS (ros2cli is not on PyPI): `hexapod topic list|info|echo|hz`, `hexapod param
list|get|set`, `hexapod service list|call` and `hexapod node list` on a run's ROS domain.

The domain: --domain N, else --run BAG (the domain the run wrote to BAG.logs/run.yaml),
else ROS_DOMAIN_ID, else 0; discovery is LOCALHOST unless ROS_AUTOMATIC_DISCOVERY_RANGE says
otherwise (a run's is). A run prints its domain as it starts (`<name>: ROS_DOMAIN_ID=N`),
and so does `replay`.

Message types are imported from their type string ('sensor_msgs/msg/Imu', 'std_srvs/srv/
Trigger'), and messages are read and written through the generated classes' own
introspection (get_fields_and_field_types), as rosidl_runtime_py does (it is not on PyPI
either). The parsing and formatting below (to_yaml, fill_message, param_value, hz_stats, ...)
are pure: tested without ROS. The commands themselves (RosTool and cmd_*) are plumbing.
"""
from __future__ import annotations

import argparse
import array
import importlib
import math
import os
from pathlib import Path
import re
import sys
import time
from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple

import yaml

TRUNCATE = 128      # ros2cli's default truncate length for strings and arrays
FLOAT_TYPES = {'float', 'double', 'float32', 'float64', 'long double'}
INT_TYPES = {'byte', 'octet', 'char', 'int8', 'uint8', 'int16', 'uint16', 'int32', 'uint32',
             'int64', 'uint64'}


class ToolError(ValueError):
    """What a tool says to its user and exits 2 with (the cli prints 'hexapod: error: ...')."""


class ToolTimeout(TimeoutError):
    """Nothing answered in time."""


# -- types --------------------------------------------------------------------------------

def split_type(type_name: str, kind: str = 'msg') -> Tuple[str, str, str]:
    """('pkg', 'msg'|'srv', 'Name') of 'pkg/msg/Name' or 'pkg/Name' (kind assumed)."""
    parts = type_name.strip().split('/')
    if len(parts) == 2:
        parts = [parts[0], kind, parts[1]]
    if len(parts) != 3 or not all(re.fullmatch(r'[A-Za-z_][A-Za-z0-9_]*', p) for p in parts) \
            or parts[1] not in ('msg', 'srv', 'action'):
        raise ToolError(f'bad type {type_name!r}: expected pkg/{kind}/Name, e.g. '
                        + ('std_srvs/srv/Trigger' if kind == 'srv' else 'sensor_msgs/msg/Imu'))
    return parts[0], parts[1], parts[2]


def import_type(type_name: str, kind: str = 'msg') -> type:
    """The generated class of a message or service type string."""
    pkg, sub, name = split_type(type_name, kind)
    try:
        module = importlib.import_module(f'{pkg}.{sub}')
    except ImportError:
        raise ToolError(f'unknown type {type_name}: no Python package {pkg}.{sub} (built and '
                        'sourced? `source scripts/env.sh`)') from None
    try:
        return getattr(module, name)
    except AttributeError:
        names = sorted(n for n in dir(module) if n[:1].isupper() and not n.startswith('_'))
        raise ToolError(f'unknown type {type_name}: {pkg}.{sub} has no {name} (it has: '
                        f'{", ".join(names[:20])})') from None


def type_string(cls: type) -> str:
    """'pkg/msg/Name' of a generated class (what the graph lists)."""
    pkg, sub = cls.__module__.split('.')[:2]
    return f'{pkg}/{sub}/{cls.__name__}'


def _is_message(value: Any) -> bool:
    return hasattr(type(value), 'get_fields_and_field_types')


def _element_type(field_type: str) -> Tuple[str, bool]:
    """('base type', is a sequence or array) of a field type string, e.g.
    'sequence<geometry_msgs/Point, 3>' -> ('geometry_msgs/Point', True)."""
    t = field_type.strip()
    m = re.fullmatch(r'sequence<\s*([^,>]+)\s*(,\s*\d+\s*)?>', t)
    if m:
        return m.group(1).strip(), True
    m = re.fullmatch(r'(.+?)\[\s*\d*\s*\]', t)
    if m:
        return m.group(1).strip(), True
    return re.sub(r'<=\s*\d+$', '', t).strip(), False


# -- message -> YAML ----------------------------------------------------------------------

def to_plain(value: Any, truncate: Optional[int] = TRUNCATE, no_arr: bool = False,
             no_str: bool = False) -> Any:
    """A message as plain Python (dicts in field order, lists, numbers, strings), as
    rosidl_runtime_py.message_to_ordereddict: strings and arrays longer than `truncate`
    cut to it and '...' (None: whole); no_arr / no_str: '<sequence type: ..., length: N>'
    and '<string length: N>' instead."""
    if _is_message(value):
        out = {}
        for name, ftype in value.get_fields_and_field_types().items():
            field = getattr(value, name)
            if no_arr and _element_type(ftype)[1] and not isinstance(field, str):
                out[name] = f'<sequence type: {_element_type(ftype)[0]}, length: {len(field)}>'
            elif no_str and isinstance(field, str):
                out[name] = f'<string length: {len(field)}>'
            else:
                out[name] = to_plain(field, truncate, no_arr, no_str)
        return out
    if isinstance(value, str):
        if truncate is not None and len(value) > truncate:
            return value[:truncate] + '...'
        return value
    if isinstance(value, (bytes, bytearray)):
        value = list(value)
    if hasattr(value, 'tolist') and not isinstance(value, (int, float, bool)):  # numpy
        value = value.tolist()
    if isinstance(value, (list, tuple, array.array)):
        items = [to_plain(v, truncate, no_arr, no_str) for v in value]
        if truncate is not None and len(items) > truncate:
            items = items[:truncate] + ['...']
        return items
    if isinstance(value, bytes):
        return list(value)
    return value


class _Dumper(yaml.SafeDumper):
    pass


def _float(dumper: yaml.SafeDumper, v: float) -> Any:
    if math.isnan(v):
        text = '.nan'
    elif math.isinf(v):
        text = '.inf' if v > 0 else '-.inf'
    else:
        text = repr(v)
    return dumper.represent_scalar('tag:yaml.org,2002:float', text)


_Dumper.add_representer(float, _float)


def to_yaml(value: Any, truncate: Optional[int] = TRUNCATE, no_arr: bool = False,
            no_str: bool = False, flow_style: bool = False) -> str:
    """A message (or plain data) as the YAML `ros2 topic echo` prints (field order kept)."""
    plain = to_plain(value, truncate, no_arr, no_str) if _is_message(value) else value
    return yaml.dump(plain, Dumper=_Dumper, sort_keys=False, default_flow_style=flow_style,
                     width=float('inf'), allow_unicode=True)


def select_field(plain: Any, path: str) -> Any:
    """--field a.b.c of a plain message (ToolError naming the fields there are)."""
    value = plain
    for i, part in enumerate(p for p in path.split('.') if p):
        if isinstance(value, dict) and part in value:
            value = value[part]
        elif isinstance(value, list) and part.isdigit() and int(part) < len(value):
            value = value[int(part)]
        else:
            where = '.'.join(path.split('.')[:i]) or 'the message'
            has = ', '.join(value) if isinstance(value, dict) else f'{type(value).__name__}'
            raise ToolError(f'--field {path}: {where} has no {part!r} (it has: {has})')
    return value


# -- YAML -> message ----------------------------------------------------------------------

def parse_values(text: Optional[str], what: str = 'values') -> Dict[str, Any]:
    """The YAML mapping a command line gives a request or a message ('{}' or '' : none)."""
    if text is None or not text.strip():
        return {}
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as e:
        raise ToolError(f'{what} {text!r}: not YAML ({str(e).splitlines()[0]})') from None
    if data is None:
        return {}
    if not isinstance(data, dict):
        raise ToolError(f'{what} {text!r}: expected a YAML mapping like "{{data: true}}"')
    return data


def _coerce(value: Any, base: str, where: str) -> Any:
    if base in FLOAT_TYPES:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ToolError(f'{where}: a {base} field, got {value!r}')
        return float(value)
    if base in INT_TYPES:
        if isinstance(value, bool) or not isinstance(value, int):
            if isinstance(value, float) and value.is_integer():
                return int(value)
            raise ToolError(f'{where}: an integer ({base}) field, got {value!r}')
        return value
    if base == 'boolean':
        if not isinstance(value, bool):
            raise ToolError(f'{where}: a boolean field (true/false), got {value!r}')
        return value
    if base.startswith('string') or base.startswith('wstring'):
        if not isinstance(value, str):
            raise ToolError(f'{where}: a string field, got {value!r}')
        return value
    return value


def fill_message(msg: Any, values: Dict[str, Any], where: str = '') -> Any:
    """Set a message's fields from a plain mapping, nested messages and sequences included
    (rosidl_runtime_py.set_message_fields); ToolError naming a field that is not there or a
    value of the wrong type. Returns msg."""
    fields = msg.get_fields_and_field_types()
    for name, value in values.items():
        path = f'{where}.{name}' if where else str(name)
        if name not in fields:
            raise ToolError(f'{type_string(type(msg))} has no field {path!r} (its fields: '
                            f'{", ".join(fields) or "none"})')
        base, seq = _element_type(fields[name])
        if seq:
            if not isinstance(value, (list, tuple)):
                raise ToolError(f'{path}: a sequence field ({fields[name]}), got {value!r}')
            items = [_field_value(getattr(msg, name), base, v, f'{path}[{i}]', True)
                     for i, v in enumerate(value)]
            value = items
        else:
            value = _field_value(getattr(msg, name), base, value, path, False)
        try:
            setattr(msg, name, value)
        except (AssertionError, TypeError, ValueError) as e:
            raise ToolError(f'{path}: {value!r} refused ({e or "wrong type or size"})') \
                from None
    return msg


def _field_value(current: Any, base: str, value: Any, path: str, element: bool) -> Any:
    if '/' in base:                         # a nested message
        cls = import_type(base) if element or not _is_message(current) else type(current)
        if not isinstance(value, dict):
            raise ToolError(f'{path}: a {base} message (a mapping), got {value!r}')
        return fill_message(cls(), value, path)
    return _coerce(value, base, path)


# -- parameters ---------------------------------------------------------------------------

PARAM_TYPES = {1: 'Boolean', 2: 'Integer', 3: 'Double', 4: 'String', 5: 'Byte', 6: 'Boolean',
               7: 'Integer', 8: 'Double', 9: 'String'}   # rcl_interfaces ParameterType


def param_python(value: Any) -> Any:
    """The Python value of an rcl_interfaces ParameterValue (None: not set)."""
    t = value.type
    fields = {1: 'bool_value', 2: 'integer_value', 3: 'double_value', 4: 'string_value',
              5: 'byte_array_value', 6: 'bool_array_value', 7: 'integer_array_value',
              8: 'double_array_value', 9: 'string_array_value'}
    if t not in fields:
        return None
    v = getattr(value, fields[t])
    return list(v) if t >= 5 else v


def format_param(value: Any, hide_type: bool = False) -> str:
    """`ros2 param get`'s line for a ParameterValue: 'Double value is: 250.0'."""
    py = param_python(value)
    if py is None:
        return 'Parameter not set.'
    if hide_type:
        return str(py)
    kind = PARAM_TYPES[value.type]
    return f'{kind} values are: {py}' if value.type >= 5 else f'{kind} value is: {py}'


def param_value(text: str, current: Any = None) -> Any:
    """A ParameterValue from the command line's text, read as YAML (ros2 param set does so)
    and made the current value's type where that loses nothing (250 for a double is 250.0);
    ToolError for a value of another type than the parameter's."""
    from rcl_interfaces.msg import ParameterType as T, ParameterValue
    try:
        v = yaml.safe_load(text)
    except yaml.YAMLError:
        v = text
    out = ParameterValue()
    want = None if current is None or current.type == T.PARAMETER_NOT_SET else current.type
    if want in (T.PARAMETER_STRING, ) and not isinstance(v, str):
        v = text                                # '1.5' for a string parameter: the text
    if want in (T.PARAMETER_DOUBLE, T.PARAMETER_DOUBLE_ARRAY):
        if isinstance(v, int) and not isinstance(v, bool):
            v = float(v)
        elif isinstance(v, list) and all(isinstance(x, (int, float)) and not isinstance(
                x, bool) for x in v):
            v = [float(x) for x in v]
    if isinstance(v, bool):
        out.type, out.bool_value = T.PARAMETER_BOOL, v
    elif isinstance(v, int):
        out.type, out.integer_value = T.PARAMETER_INTEGER, v
    elif isinstance(v, float):
        out.type, out.double_value = T.PARAMETER_DOUBLE, v
    elif isinstance(v, str):
        out.type, out.string_value = T.PARAMETER_STRING, v
    elif isinstance(v, list) and v and all(isinstance(x, bool) for x in v):
        out.type, out.bool_array_value = T.PARAMETER_BOOL_ARRAY, v
    elif isinstance(v, list) and v and all(isinstance(x, int) and not isinstance(x, bool)
                                           for x in v):
        out.type, out.integer_array_value = T.PARAMETER_INTEGER_ARRAY, v
    elif isinstance(v, list) and v and all(isinstance(x, float) for x in v):
        out.type, out.double_array_value = T.PARAMETER_DOUBLE_ARRAY, v
    elif isinstance(v, list) and v and all(isinstance(x, str) for x in v):
        out.type, out.string_array_value = T.PARAMETER_STRING_ARRAY, v
    else:
        raise ToolError(f'value {text!r}: not a parameter value (a bool, integer, double, '
                        'string, or a non-empty list of one of those)')
    if want is not None and out.type != want:
        raise ToolError(f'wrong type: the parameter is a {_type_name(want)}, {text!r} is a '
                        f'{_type_name(out.type)}')
    return out


def _type_name(t: int) -> str:
    return PARAM_TYPES.get(t, 'unset').lower() + (' array' if t >= 5 else '')


# -- rates --------------------------------------------------------------------------------

def hz_stats(times: Sequence[float], window: int = 10000) -> Optional[Dict[str, float]]:
    """`ros2 topic hz`'s numbers from receive times (s): over the last `window` intervals,
    the average rate, min, max and standard deviation of the interval; None below two."""
    t = list(times)[-(window + 1):]
    if len(t) < 2:
        return None
    dts = [b - a for a, b in zip(t, t[1:])]
    mean = sum(dts) / len(dts)
    std = math.sqrt(sum((d - mean) ** 2 for d in dts) / len(dts))
    return dict(rate=1.0 / mean if mean > 0 else float('inf'), min=min(dts), max=max(dts),
                std=std, window=len(dts))


def format_hz(stats: Optional[Dict[str, float]]) -> str:
    if stats is None:
        return 'no new messages'
    return (f'average rate: {stats["rate"]:.3f}\n\tmin: {stats["min"]:.3f}s max: '
            f'{stats["max"]:.3f}s std dev: {stats["std"]:.5f}s window: {stats["window"]}')


# -- names and the domain -----------------------------------------------------------------

def full_name(name: str, what: str = 'name') -> str:
    """A graph name made absolute ('leg_lf' -> '/leg_lf'); ToolError for an empty one."""
    name = name.strip()
    if not name or not re.fullmatch(r'/?[A-Za-z_~][A-Za-z0-9_/~]*', name):
        raise ToolError(f'bad {what} {name!r}')
    return name if name.startswith('/') else '/' + name


def hidden(name: str) -> bool:
    """A hidden name (a part starting with '_', e.g. this tool's own node's services), which
    ros2cli leaves out of its lists too."""
    return any(part.startswith('_') for part in name.split('/'))


def node_name(name: str, namespace: str) -> str:
    return (namespace.rstrip('/') + '/' + name) if namespace != '/' else '/' + name


def run_domain(path: str) -> int:
    """The domain a run wrote to its logs (BAG.logs/run.yaml), from the bag or the logs."""
    p = Path(path)
    candidates = [p / 'run.yaml', p.with_name(p.name + '.logs') / 'run.yaml']
    for c in candidates:
        if c.is_file():
            data = yaml.safe_load(c.read_text()) or {}
            if 'ros_domain_id' in data:
                return int(data['ros_domain_id'])
    raise ToolError(f'--run {path}: no run.yaml there or in {p.name}.logs/ (a run writes '
                    'its domain there as it starts)')


def choose_domain(domain: Optional[int], run: Optional[str],
                  env: Optional[Dict[str, str]] = None) -> int:
    """--domain, else --run's, else ROS_DOMAIN_ID, else 0."""
    env = os.environ if env is None else env
    if domain is not None:
        return domain
    if run:
        return run_domain(run)
    text = env.get('ROS_DOMAIN_ID', '').strip()
    if not text:
        return 0
    if not text.isdigit():
        raise ToolError(f'ROS_DOMAIN_ID={text!r} is not a number')
    return int(text)


def live_runs(tmp: Path = Path('/tmp')) -> List[Tuple[int, str]]:
    """(domain, holder) of the hexapod runs on this machine (their domain locks)."""
    out = []
    for f in sorted(tmp.glob('hexapod-ros-domain-*.lock')):
        m = re.fullmatch(r'hexapod-ros-domain-(\d+)(-.+)?\.lock', f.name)
        if m:
            try:
                holder = f.read_text(errors='replace').strip()
            except OSError:
                continue
            pid = holder.split()[0] if holder.split() else ''
            if pid.isdigit() and Path(f'/proc/{pid}').exists():
                ns = f' namespace /{m.group(2)[1:]}' if m.group(2) else ''
                out.append((int(m.group(1)), f'pid {pid}{ns}'))
    return sorted(out)


def domain_hint(domain: int) -> str:
    runs = live_runs()
    others = [f'{d} ({who})' for d, who in runs if d != domain]
    if not others:
        return ''
    return ('; hexapod runs on this machine are on ROS_DOMAIN_ID ' + ', '.join(others)
            + ' (--domain N)')


def _domain_arg(text: str) -> int:
    if not text.isdigit() or not 0 <= int(text) <= 232:
        raise argparse.ArgumentTypeError(f'a ROS domain is 0 to 232, got {text!r}')
    return int(text)


# -- the ROS side -------------------------------------------------------------------------

class RosTool:
    """A hidden node (_hexapod_cli_<pid>: `node list` does not show it) on one domain; no
    parameter services or /rosout of its own. close() ends it."""

    def __init__(self, domain: int) -> None:
        import rclpy
        from hexapod_interface.ros_interface import local_discovery, make_executor
        local_discovery(os.environ)
        self.domain = domain
        self.context = rclpy.Context()
        rclpy.init(args=['--ros-args', '--disable-external-lib-logs'], context=self.context,
                   domain_id=domain)
        self.node = rclpy.create_node(f'_hexapod_cli_{os.getpid()}', context=self.context,
                                      enable_rosout=False, start_parameter_services=False)
        self.executor = make_executor(self.context)
        self.executor.add_node(self.node)
        self.born = time.monotonic()

    def spin_until(self, done: Callable[[], object], timeout: float) -> bool:
        deadline = time.monotonic() + timeout
        while not done() and time.monotonic() < deadline:
            self.executor.spin_once(timeout_sec=0.02)
        return bool(done())

    def settle(self, read: Callable[[], Any], spin_time: float) -> Any:
        """read() once this tool's participant is `spin_time` s old. Not sooner: on localhost
        Fast DDS sends a newcomer's first announcements to the first few participants' ports
        only (its initial peers range), and the others answer at their next periodic one,
        every 3 s; a graph that has not changed for a while is no sign it is all there."""
        self.spin_until(lambda: time.monotonic() >= self.born + spin_time, spin_time)
        return read()

    def topics(self) -> Dict[str, List[str]]:
        return {n: list(t) for n, t in self.node.get_topic_names_and_types()
                if not hidden(n)}

    def services(self) -> Dict[str, List[str]]:
        return {n: list(t) for n, t in self.node.get_service_names_and_types()
                if not hidden(n)}

    def nodes(self) -> List[str]:
        return sorted(node_name(n, ns) for n, ns in
                      self.node.get_node_names_and_namespaces() if not n.startswith('_'))

    def wait_for(self, read: Callable[[], Dict[str, Any]], name: str, timeout: float) -> Any:
        """read()[name] once discovered (None after timeout)."""
        found: Dict[str, Any] = {}

        def there() -> bool:
            found.update(read())
            return name in found
        self.spin_until(there, timeout)
        return found.get(name)

    def where(self) -> str:
        return f'ROS_DOMAIN_ID {self.domain}' + domain_hint(self.domain)

    def call(self, srv_type: type, name: str, request: Any, timeout: float) -> Any:
        client = self.node.create_client(srv_type, name)
        try:
            if not self.spin_until(client.service_is_ready, timeout):
                raise ToolTimeout(f'service {name} did not become ready within {timeout:g} s '
                                  f'on {self.where()}')
            future = client.call_async(request)
            if not self.spin_until(future.done, timeout):
                raise ToolTimeout(f'service {name} did not answer within {timeout:g} s')
            if future.exception() is not None:
                raise RuntimeError(f'service {name}: {future.exception()}')
            return future.result()
        finally:
            self.node.destroy_client(client)

    def close(self) -> None:
        import rclpy
        if self._shared.get(self.domain) is self:
            del self._shared[self.domain]
        self.executor.shutdown()
        self.node.destroy_node()
        rclpy.try_shutdown(context=self.context)

    def __enter__(self) -> 'RosTool':
        self._own = list(self.node.subscriptions)
        return self

    def __exit__(self, *exc: Any) -> None:
        """The command's subscriptions go; the node stays (shared())."""
        for sub in list(self.node.subscriptions):
            if sub not in self._own:
                self.node.destroy_subscription(sub)

    _shared: Dict[int, 'RosTool'] = {}

    @classmethod
    def shared(cls, domain: int) -> 'RosTool':
        """One tool per domain and process, closed at exit: a participant that joins again
        right after its predecessor left is discovered only at the others' next
        announcement (about 3 s with Fast DDS), one that stays is known at once."""
        tool = cls._shared.get(domain)
        if tool is None:
            import atexit
            tool = cls._shared[domain] = cls(domain)
            atexit.register(tool.close)
        return tool


def _tool(args: Any) -> RosTool:
    return RosTool.shared(choose_domain(args.domain, args.run))


def _echo_qos(infos: Sequence[Any]) -> Any:
    """The QoS `ros2 topic echo` would choose: reliable / transient local where every
    publisher offers it (a latched topic's last message is then received), else best
    effort / volatile, depth 10."""
    from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
    qos = QoSProfile(depth=10)
    offered = [i.qos_profile for i in infos]
    qos.reliability = ReliabilityPolicy.RELIABLE if offered and all(
        q.reliability == ReliabilityPolicy.RELIABLE for q in offered) else \
        ReliabilityPolicy.BEST_EFFORT
    qos.durability = DurabilityPolicy.TRANSIENT_LOCAL if offered and all(
        q.durability == DurabilityPolicy.TRANSIENT_LOCAL for q in offered) else \
        DurabilityPolicy.VOLATILE
    return qos


def _topic_type(tool: RosTool, topic: str, given: Optional[str], timeout: float) -> str:
    types = tool.wait_for(tool.topics, topic, timeout)
    if types is None:
        known = sorted(tool.topics())
        raise ToolError(f'unknown topic {topic} on {tool.where()} (its topics: '
                        f'{", ".join(known[:30]) or "none"}' + (', ...' if len(known) > 30
                                                                else '') + ')')
    if given:
        split_type(given)
        if type_string(import_type(given)) not in types:
            raise ToolError(f'wrong type: {topic} is {", ".join(types)}, not {given}')
        return type_string(import_type(given))
    return types[0]


# -- commands -----------------------------------------------------------------------------

def cmd_topic_list(args: Any) -> int:
    with _tool(args) as tool:
        topics = tool.settle(tool.topics, args.spin_time)
    for name in sorted(topics):
        print(f'{name} [{", ".join(topics[name])}]' if args.show_types else name)
    return 0


def cmd_topic_info(args: Any) -> int:
    topic = full_name(args.topic, 'topic')
    with _tool(args) as tool:
        types = _topic_type(tool, topic, None, args.timeout)
        tool.settle(lambda: None, args.spin_time)
        pubs = tool.node.get_publishers_info_by_topic(topic)
        subs = [s for s in tool.node.get_subscriptions_info_by_topic(topic)
                if not s.node_name.startswith('_')]
    print(f'Type: {types}\nPublisher count: {len(pubs)}\nSubscription count: {len(subs)}')
    if args.verbose:
        for kind, infos in (('Publisher', pubs), ('Subscription', subs)):
            for i in infos:
                print(f'  {kind}: {node_name(i.node_name, i.node_namespace)}')
    return 0


def cmd_topic_echo(args: Any) -> int:
    topic = full_name(args.topic, 'topic')
    with _tool(args) as tool:
        msgtype = _topic_type(tool, topic, args.type, args.timeout)
        cls = import_type(msgtype)
        tool.spin_until(lambda: tool.node.get_publishers_info_by_topic(topic), args.timeout)
        qos = _echo_qos(tool.node.get_publishers_info_by_topic(topic))
        got: List[Any] = []
        tool.node.create_subscription(cls, topic, got.append, qos)
        truncate = None if args.full_length else args.truncate_length
        shown, deadline = 0, time.monotonic() + args.timeout if args.once else None
        try:
            while True:
                if deadline is not None and time.monotonic() > deadline:
                    raise ToolTimeout(f'no message on {topic} within {args.timeout:g} s')
                tool.executor.spin_once(timeout_sec=0.05)
                while got:
                    msg = got.pop(0)
                    plain = to_plain(msg, truncate, args.no_arr, args.no_str)
                    if args.field:
                        plain = select_field(plain, args.field)
                    print(to_yaml(plain, flow_style=args.flow_style), end='')
                    print('---', flush=True)
                    shown += 1
                    if args.once:
                        return 0
        except KeyboardInterrupt:
            return 0


def cmd_topic_hz(args: Any) -> int:
    topic = full_name(args.topic, 'topic')
    with _tool(args) as tool:
        msgtype = _topic_type(tool, topic, None, args.timeout)
        tool.spin_until(lambda: tool.node.get_publishers_info_by_topic(topic), args.timeout)
        qos = _echo_qos(tool.node.get_publishers_info_by_topic(topic))
        times: List[float] = []
        tool.node.create_subscription(import_type(msgtype), topic,
                                      lambda _: times.append(time.monotonic()), qos, raw=True)
        start = time.monotonic()
        end = start + args.duration if args.duration else math.inf
        next_print, printed = start + 1.0, 0
        try:
            while time.monotonic() < end:
                tool.executor.spin_once(timeout_sec=0.02)
                if time.monotonic() >= next_print:
                    next_print += 1.0
                    if len(times) > printed:
                        print(format_hz(hz_stats(times, args.window)), flush=True)
                        printed = len(times)
                    elif times:
                        print('no new messages', flush=True)
        except KeyboardInterrupt:
            pass
    if len(times) < 2:
        raise ToolTimeout(f'fewer than two messages on {topic} in '
                          f'{time.monotonic() - start:.1f} s')
    return 0


def cmd_node_list(args: Any) -> int:
    with _tool(args) as tool:
        nodes = tool.settle(tool.nodes, args.spin_time)
    print('\n'.join(nodes))
    return 0


def _node_services(tool: RosTool, node: str, timeout: float) -> None:
    """ToolError unless `node` is on the graph with its parameter services."""
    there = tool.spin_until(lambda: node in tool.nodes(), timeout)
    if not there:
        raise ToolError(f'no node {node} on {tool.where()} (its nodes: '
                        f'{", ".join(tool.nodes()) or "none"})')


def _list_parameters(tool: RosTool, node: str, timeout: float) -> List[str]:
    from rcl_interfaces.srv import ListParameters
    res = tool.call(ListParameters, f'{node}/list_parameters', ListParameters.Request(),
                    timeout)
    return sorted(res.result.names)


def _get_parameters(tool: RosTool, node: str, names: Sequence[str], timeout: float
                    ) -> List[Any]:
    """Their values (a ParameterValue of type NOT_SET for one the node does not have: rclpy
    answers such a request with no values at all)."""
    from rcl_interfaces.msg import ParameterValue
    from rcl_interfaces.srv import GetParameters
    values = list(tool.call(GetParameters, f'{node}/get_parameters',
                            GetParameters.Request(names=list(names)), timeout).values)
    return values if len(values) == len(names) else [ParameterValue() for _ in names]


def cmd_param_list(args: Any) -> int:
    with _tool(args) as tool:
        if args.node:
            nodes = [full_name(args.node, 'node')]
            _node_services(tool, nodes[0], args.timeout)
        else:
            nodes = tool.settle(tool.nodes, args.spin_time)
        for node in nodes:
            try:
                names = _list_parameters(tool, node, args.timeout)
            except ToolTimeout:
                if args.node:
                    raise
                continue            # a node without parameter services
            print(f'{node}:')
            for name in names:
                print(f'  {name}')
    return 0


def _unknown_parameter(tool: RosTool, node: str, name: str, timeout: float) -> ToolError:
    names = _list_parameters(tool, node, timeout)
    close = [n for n in names if name.split('.')[-1] in n or n in name][:5]
    return ToolError(f'unknown parameter {name} of {node}' + (
        f' (did you mean: {", ".join(close)}?)' if close else '') +
        f'; `hexapod param list {node}` lists its {len(names)}')


def cmd_param_get(args: Any) -> int:
    node = full_name(args.node, 'node')
    with _tool(args) as tool:
        _node_services(tool, node, args.timeout)
        value = _get_parameters(tool, node, [args.name], args.timeout)[0]
        if param_python(value) is None:
            raise _unknown_parameter(tool, node, args.name, args.timeout)
    print(format_param(value, args.hide_type))
    return 0


def cmd_param_set(args: Any) -> int:
    from rcl_interfaces.msg import Parameter
    from rcl_interfaces.srv import SetParameters
    node = full_name(args.node, 'node')
    with _tool(args) as tool:
        _node_services(tool, node, args.timeout)
        current = _get_parameters(tool, node, [args.name], args.timeout)[0]
        if param_python(current) is None:
            raise _unknown_parameter(tool, node, args.name, args.timeout)
        value = param_value(args.value, current)
        res = tool.call(SetParameters, f'{node}/set_parameters', SetParameters.Request(
            parameters=[Parameter(name=args.name, value=value)]), args.timeout)
    result = res.results[0]
    if result.successful:
        print('Set parameter successful')
        return 0
    print(f'Setting parameter failed: {result.reason}', file=sys.stderr)
    return 1


def cmd_service_list(args: Any) -> int:
    with _tool(args) as tool:
        services = tool.settle(tool.services, args.spin_time)
    for name in sorted(services):
        print(f'{name} [{", ".join(services[name])}]' if args.show_types else name)
    return 0


def cmd_service_call(args: Any) -> int:
    service = full_name(args.service, 'service')
    if args.type and args.values is None and re.search(r'[{:]', args.type):
        args.type, args.values = None, args.type        # `call /srv "{data: true}"`
    with _tool(args) as tool:
        types = tool.wait_for(tool.services, service, args.timeout)
        if types is None:
            known = sorted(s for s in tool.services() if not s.rsplit('/', 1)[-1].startswith(
                ('describe_', 'get_param', 'list_param', 'set_param', 'get_type_desc')))
            raise ToolError(f'no service {service} on {tool.where()} (its services but the '
                            f'nodes\' parameter services: {", ".join(known[:30]) or "none"})')
        srv_name = type_string(import_type(args.type, 'srv')) if args.type else types[0]
        if srv_name not in types:
            raise ToolError(f'wrong type: {service} is {", ".join(types)}, not {args.type}')
        srv = import_type(srv_name, 'srv')
        request = fill_message(srv.Request(), parse_values(args.values, 'request'))
        print(f'requester: making request: {srv_name}\n' + to_yaml(request, None), end='')
        response = tool.call(srv, service, request, args.timeout)
    print('response:\n' + to_yaml(response, None), end='')
    return 0


# -- the command line ---------------------------------------------------------------------

def _common(p: argparse.ArgumentParser, timeout: float = 5.0) -> None:
    p.add_argument('--domain', type=_domain_arg, metavar='N',
                   help='ROS_DOMAIN_ID to look at (default: --run\'s, else $ROS_DOMAIN_ID, '
                   'else 0; a run prints its own as it starts)')
    p.add_argument('--run', metavar='BAG', help="the domain of the run recording BAG (from "
                   "BAG.logs/run.yaml)")
    p.add_argument('--timeout', type=float, default=timeout, metavar='S',
                   help='how long to wait for discovery and answers (default: %(default)g s)')


def _listing(p: argparse.ArgumentParser) -> None:
    p.add_argument('--spin-time', type=float, default=3.5, metavar='S',
                   help='discovery time: the list is of what answered by then (default: '
                   '%(default)g s; Fast DDS on localhost: some participants answer a newcomer '
                   'only at their next announcement, every 3 s)')


DOC = ("On a run's ROS domain: --domain N, or --run BAG, else $ROS_DOMAIN_ID (a run prints "
       'its domain as it starts; so does replay). Discovery: localhost, as runs have it.')


def _verbs(sub: Any, name: str, text: str) -> Any:
    import textwrap
    return sub.add_parser(name, None, help=text, description=textwrap.fill(
        f'{text}. {DOC}', 90)).add_subparsers(
        dest='verb', required=True, metavar='VERB', help='what to do (VERB --help: its options)')


def add_parsers(sub: Any) -> None:
    """`topic`, `param`, `service` and `node` as subcommands of `hexapod` (cli._Subcommands)."""
    _add_topic(_verbs(sub, 'topic', "a live run's topics: list, info, echo, hz (ros2 topic)"))
    _add_param(_verbs(sub, 'param', "a live node's parameters: list, get, set (ros2 param)"))
    _add_service(_verbs(sub, 'service', "a live run's services: list, call (ros2 service)"))
    p = _verbs(sub, 'node', "a live run's nodes (ros2 node list)").add_parser(
        'list', help='the nodes')
    _common(p), _listing(p), p.set_defaults(func=cmd_node_list)


def _add_topic(t: Any) -> None:
    p = t.add_parser('list', help='the topics')
    p.add_argument('-t', '--show-types', action='store_true', help='with their types')
    _common(p), _listing(p), p.set_defaults(func=cmd_topic_list)
    p = t.add_parser('info', help="a topic's type and its publisher and subscription counts")
    p.add_argument('topic', help='e.g. /imu')
    p.add_argument('-v', '--verbose', action='store_true', help='name the nodes')
    _common(p), _listing(p), p.set_defaults(func=cmd_topic_info)
    p = t.add_parser('echo', help="a topic's messages as YAML")
    p.add_argument('topic', help='e.g. /imu')
    p.add_argument('type', nargs='?', help='its type (default: the graph\'s)')
    p.add_argument('--once', action='store_true', help='one message, then exit (an error '
                   'after --timeout without one)')
    p.add_argument('--field', help='only this field, e.g. orientation or header.stamp')
    p.add_argument('--truncate-length', type=int, default=TRUNCATE, metavar='N',
                   help='strings and arrays cut at N (default: %(default)s)')
    p.add_argument('--full-length', action='store_true', help='nothing cut')
    p.add_argument('--no-arr', action='store_true', help='arrays as their length')
    p.add_argument('--no-str', action='store_true', help='strings as their length')
    p.add_argument('--flow-style', action='store_true', help='YAML flow style')
    _common(p), p.set_defaults(func=cmd_topic_echo)
    p = t.add_parser('hz', help="a topic's rate, every second (wall clock)")
    p.add_argument('topic', help='e.g. /tf')
    p.add_argument('--window', '-w', type=int, default=10000, help='intervals averaged')
    p.add_argument('--duration', type=float, metavar='S', help='stop after S s (default: '
                   'Ctrl-C)')
    _common(p), p.set_defaults(func=cmd_topic_hz)


def _add_param(pa: Any) -> None:
    p = pa.add_parser('list', help="every node's parameter names, or one node's")
    p.add_argument('node', nargs='?', help='e.g. /leg_lf (default: every node)')
    _common(p), _listing(p), p.set_defaults(func=cmd_param_list)
    p = pa.add_parser('get', help="a parameter's value")
    p.add_argument('node', help='e.g. /leg_lf')
    p.add_argument('name', help='e.g. omega_n')
    p.add_argument('--hide-type', action='store_true', help='the value alone')
    _common(p), p.set_defaults(func=cmd_param_get)
    p = pa.add_parser('set', help='set a parameter (YAML value; a number is made the '
                      "parameter's type); a run fails on a change unless its config says "
                      'live_parameters: true')
    p.add_argument('node', help='e.g. /leg_lf')
    p.add_argument('name', help='e.g. omega_n')
    p.add_argument('value', help='e.g. 250')
    _common(p), p.set_defaults(func=cmd_param_set)


def _add_service(s: Any) -> None:
    p = s.add_parser('list', help='the services')
    p.add_argument('-t', '--show-types', action='store_true', help='with their types')
    _common(p), _listing(p), p.set_defaults(func=cmd_service_list)
    p = s.add_parser('call', help='call a service, e.g. /stand_up std_srvs/srv/Trigger')
    p.add_argument('service', help='e.g. /stand_up')
    p.add_argument('type', nargs='?', help="its type (default: the graph's)")
    p.add_argument('values', nargs='?', help='the request as YAML, e.g. "{data: true}"')
    _common(p), p.set_defaults(func=cmd_service_call)
