"""Echo node: republishes raw CDR from one topic on another, without deserialising.

Parameters: ``type`` (e.g. ``hexapod_msgs/msg/LegTarget``), ``input``, ``output`` topics, and
``decode`` (false: raw bytes; true: every message deserialised and serialised again in this
process, which checks that its type support reads what the sender wrote).
Used to check interfaces across processes and as the trivial command source of benchmarks.
"""
from rclpy.node import Node

from .ros_interface import import_message, run_node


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
