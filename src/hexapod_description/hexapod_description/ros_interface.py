"""What the project's nodes share on the ROS side: the QoS of the robot interface and
planner/leg topics, parameter declaration with ParameterDescriptor (description, range,
read_only), and the finiteness check of their set-parameters callbacks.

The rest of hexapod_description never imports ROS; this module does (rclpy.qos and
rcl_interfaces only).
"""
from __future__ import annotations

import math
from typing import Any, Callable, Iterable, Optional, Tuple

from rcl_interfaces.msg import FloatingPointRange, ParameterDescriptor, SetParametersResult
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

# Sensor, command, target and state topics: reliable, keep last 10 (lockstep loses nothing).
INTERFACE_QOS = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE,
                           history=HistoryPolicy.KEEP_LAST, durability=DurabilityPolicy.VOLATILE)


def declare(node: Any, name: str, default: Any, description: str,
            value_range: Optional[Tuple[float, float]] = None, read_only: bool = False) -> Any:
    """Declare a parameter with its descriptor and return its (possibly overridden) value.

    A float with a range is checked by rclpy against the range; NaN/inf raise ValueError here
    (rclpy's range check lets NaN through).
    """
    d = ParameterDescriptor(description=description, read_only=read_only)
    if value_range is not None:
        d.floating_point_range = [FloatingPointRange(from_value=float(value_range[0]),
                                                     to_value=float(value_range[1]))]
    value = node.declare_parameter(name, default, d).value
    if isinstance(value, float) and not math.isfinite(value):
        raise ValueError(f'parameter {name} must be finite, got {value}')
    return value


def reject_non_finite(params: Iterable[Any]) -> SetParametersResult:
    """Set-parameters check: refuse NaN/inf doubles (the ranges are rclpy's job)."""
    for p in params:
        v = p.value
        if isinstance(v, float) and not math.isfinite(v):
            return SetParametersResult(successful=False, reason=f'{p.name} must be finite')
    return SetParametersResult(successful=True)


def finish_node(node: Any) -> None:
    """Last words of a node before destroy_node(): a driver's close() (torque off, ports) and
    a bridge's log_stats(), where it has them."""
    for final in ('close', 'log_stats'):
        if hasattr(node, final):
            getattr(node, final)()


def run_node(factory: Callable[[], Any], label: str, args: Optional[list] = None) -> int:
    """The main() of a node, as in ros2/demos: init, spin (or the node's own run(executor)
    loop, for drivers that pace themselves), and on Ctrl-C or external shutdown
    finish_node(), destroy_node() and try_shutdown(). A ValueError or FileNotFoundError from
    the constructor (invalid parameters) prints '<label>: error: ...' and returns 2."""
    import rclpy
    from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
    rclpy.init(args=args)
    node = None
    code = 0
    try:
        node = factory()
        if hasattr(node, 'run'):
            executor = SingleThreadedExecutor()
            executor.add_node(node)
            node.run(executor)
        else:
            rclpy.spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except (ValueError, FileNotFoundError) as e:
        print(f'{label}: error: {e}', flush=True)
        code = 2
    finally:
        if node is not None:
            finish_node(node)
            node.destroy_node()
        rclpy.try_shutdown()
    return code
