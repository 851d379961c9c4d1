"""The graph of an experiment config, for a ROS 2 system install:

    ros2 launch hexapod_bringup sim.launch.py config:=case4

The same nodes and parameters `hexapod run` starts (hexapod_bringup.graph.launch_nodes, from
the config's experiment YAML, or a shipped name), without the recorder: record with
`ros2 bag record -s mcap -a`, or use `hexapod run` for the project's lossless recorder.
"""
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument, OpaqueFunction
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node


def _nodes(context):
    from hexapod_experiment.experiment import load_experiment, resolve_experiment
    from hexapod_bringup.graph import launch_nodes
    exp = load_experiment(resolve_experiment(LaunchConfiguration('config').perform(context)))
    return [Node(package=n['package'], executable=n['executable'], name=n['name'],
                 namespace=n['namespace'], remappings=n['remappings'],
                 parameters=[n['parameters']], output='screen') for n in launch_nodes(exp)]


def generate_launch_description() -> LaunchDescription:
    return LaunchDescription([
        DeclareLaunchArgument('config', default_value='case4', description='experiment YAML, '
                              'or a shipped name (case1..case5, flat_demo)'),
        OpaqueFunction(function=_nodes),
    ])
