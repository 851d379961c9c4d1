"""Echo node: republishes raw CDR from one topic on another, without deserialising.

Parameters: ``type`` (e.g. ``hexapod_msgs/msg/LegTarget``), ``input``, ``output`` topics, and
``decode`` (false: raw bytes; true: every message deserialised and serialised again in this
process, which checks that its type support reads what the sender wrote).
Used to check interfaces across processes and as the trivial command source of benchmarks.
"""
import importlib

from hexapod_interface.ros_interface import run_node
from rclpy.node import Node


def import_message(type_name: str) -> type:
    """Return the message class for 'pkg/msg/Name' (or 'pkg/Name')."""
    parts = type_name.split('/')
    if len(parts) == 2:
        parts = [parts[0], 'msg', parts[1]]
    if len(parts) != 3 or not all(parts):
        raise ValueError(f'bad message type name {type_name!r}; expected pkg/msg/Name')
    module = importlib.import_module(f'{parts[0]}.{parts[1]}')
    try:
        return getattr(module, parts[2])
    except AttributeError:
        raise ValueError(f'no message {parts[2]!r} in {parts[0]}.{parts[1]}') from None


class MsgEcho(Node):

    def __init__(self) -> None:
        super().__init__('msg_echo')
        type_name = self.declare_parameter('type', 'std_msgs/msg/String').value
        msg_type = import_message(type_name)
        self._pub = self.create_publisher(msg_type, self.declare_parameter('output', 'out').value,
                                          10)
        decode = bool(self.declare_parameter('decode', False).value)
        self.create_subscription(msg_type, self.declare_parameter('input', 'in').value,
                                 self._pub.publish, 10, raw=not decode)


def main(args=None) -> int:
    return run_node(MsgEcho, 'msg_echo', args)


if __name__ == '__main__':
    raise SystemExit(main())
