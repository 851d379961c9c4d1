<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>hexapod_viewing</name>
  <version>0.1.0</version>
  <description>Seeing a run: video and frames rendered from bags (MuJoCo offscreen), the Foxglove WebSocket view of a bag or a live run.</description>
  <maintainer email="maintainers@hexapod-reactive.org">Hexapod reactive locomotion maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>hexapod_description</exec_depend>
  <exec_depend>hexapod_experiment</exec_depend>
  <exec_depend>hexapod_interface</exec_depend>
  <exec_depend>hexapod_recording</exec_depend>
  <exec_depend>hexapod_sim_bridge</exec_depend>
  <exec_depend>rclpy</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-pil</exec_depend>
  <!-- not resolvable by rosdep, installed from PyPI (pinned in requirements/python.txt):
       foxglove-sdk, imageio-ffmpeg, mujoco -->

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
