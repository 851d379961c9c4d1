<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>hexapod_bringup</name>
  <version>0.1.0</version>
  <description>Experiment configs, process orchestration, recording, replay and reports.</description>
  <maintainer email="maintainers@hexapod-reactive.org">Hexapod reactive locomotion maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>hexapod_msgs</exec_depend>
  <exec_depend>hexapod_description</exec_depend>
  <exec_depend>hexapod_interface</exec_depend>
  <exec_depend>hexapod_sim_bridge</exec_depend>
  <exec_depend>hexapod_gait_planner</exec_depend>
  <exec_depend>hexapod_leg_controller</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>ament_index_python</exec_depend>
  <exec_depend>hexapod_dynamixel</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-pil</exec_depend>
  <!-- not resolvable by rosdep, installed from PyPI (pinned in requirements/python.txt):
       mujoco (the simulator and the renderer), rosbags, mcap and mcap-ros2-support (bags),
       imageio-ffmpeg (video), foxglove-sdk (the Foxglove WebSocket) -->

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
