<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>hexapod_description</name>
  <version>0.1.0</version>
  <description>The hexapod's parameters (one YAML), MJCF and URDF generated from it, terrain scenes and the paper's kinematics (eqs. 1-4).</description>
  <maintainer email="maintainers@hexapod-reactive.org">Hexapod reactive locomotion maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>python3-numpy</exec_depend>
  <!-- no ROS dependency: the robot interface (rclpy, messages, QoS) is hexapod_interface -->
  <exec_depend>python3-yaml</exec_depend>
  <!-- mujoco (mjcf.py compiles the model) comes from pip (requirements/python.txt); there
       is no rosdep key for it -->

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
