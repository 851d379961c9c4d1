"""The whole graph (bridge, planner, six legs) composed in one process with one executor.

    python -m hexapod_bringup.composed <experiment.yaml> [--recorder-barrier]

Same nodes and parameters as the multi-process graph (graph.graph_parameters); the bridge's
lockstep loop spins the shared executor, so every callback of every node runs on this thread.
"""
import sys

from hexapod_description.ros_interface import finish_node, make_executor
import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.parameter import Parameter

from .experiment import load_experiment
from .graph import graph_parameters


def _node_class(module: str):
    if module.endswith('bridge_node'):
        from hexapod_sim_bridge.bridge_node import SimBridge
        return SimBridge
    if module.endswith('driver_node'):
        from hexapod_dynamixel.driver_node import DynamixelDriver
        return DynamixelDriver
    if module.endswith('planner_node'):
        from hexapod_gait_planner.planner_node import GaitPlannerNode
        return GaitPlannerNode
    from hexapod_leg_controller.leg_node import LegControllerNode
    return LegControllerNode


def main(argv=None) -> int:
    import argparse
    parser = argparse.ArgumentParser(prog='python -m hexapod_bringup.composed',
                                     description=__doc__.splitlines()[0])
    parser.add_argument('config', help='experiment YAML')
    parser.add_argument('--recorder-barrier', action='store_true',
                        help='a lockstep tick waits for the recorder (graph.recorder_command)')
    args = parser.parse_args(sys.argv[1:] if argv is None else argv)
    exp = load_experiment(args.config)
    rclpy.init()
    executor = make_executor()
    nodes = []
    code = 0
    try:
        for name, (module, params) in graph_parameters(
                exp, extra_subscribers=1, monitors=0 if args.recorder_barrier else 1,
                recorder_barrier=args.recorder_barrier).items():
            overrides = [Parameter(k, value=v) for k, v in params.items()]
            node = _node_class(module)(node_name=name, parameter_overrides=overrides)
            nodes.append(node)
            executor.add_node(node)
        nodes[0].run(executor)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except ValueError as e:
        print(f'composed: error: {e}', flush=True)
        code = 2
    finally:
        for node in nodes:
            finish_node(node)
            node.destroy_node()
        rclpy.try_shutdown()
    return code


if __name__ == '__main__':
    raise SystemExit(main())
