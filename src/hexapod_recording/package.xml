<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>hexapod_recording</name>
  <version>0.1.0</version>
  <description>Recording and reading runs: the lossless recorder node (in the lockstep tick barrier), rosbag2/MCAP writing and reading, the MCAP scanner and recovery, tick bookkeeping.</description>
  <maintainer email="maintainers@hexapod-reactive.org">Hexapod reactive locomotion maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>ament_index_python</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>hexapod_description</exec_depend>
  <exec_depend>hexapod_interface</exec_depend>
  <exec_depend>rclpy</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <!-- not resolvable by rosdep, installed from PyPI (pinned in requirements/python.txt):
       mcap, rosbags -->

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
