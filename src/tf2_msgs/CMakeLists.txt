# tf2_msgs's messages (TFMessage, TF2Error) with the upstream definitions (ros2/geometry2,
# Jazzy), for an environment where ROS 2 comes from the PyPI wheels, which have no tf2_msgs.
# On a system ROS install its own tf2_msgs is used and this package is skipped
# (scripts/bootstrap). tests/test_tf.py checks that the type hash equals the upstream one.
cmake_minimum_required(VERSION 3.8)
project(tf2_msgs)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(builtin_interfaces REQUIRED)
find_package(geometry_msgs REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/TF2Error.msg"
  "msg/TFMessage.msg"
  DEPENDENCIES builtin_interfaces geometry_msgs
)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
