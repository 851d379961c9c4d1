<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>hexapod_conformance</name>
  <version>0.1.0</version>
  <description>Checks a robot driver against the robot interface (docs/robot_interface.md): topics, types, frames, rate, commands, watchdog, shutdown.</description>
  <maintainer email="maintainers@hexapod-reactive.org">Hexapod reactive locomotion maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>hexapod_bringup</exec_depend>
  <exec_depend>hexapod_description</exec_depend>
  <exec_depend>hexapod_dynamixel</exec_depend>
  <exec_depend>hexapod_dynamixel_emulator</exec_depend>
  <exec_depend>hexapod_interface</exec_depend>
  <exec_depend>hexapod_lx16a</exec_depend>
  <exec_depend>hexapod_sim_bridge</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>std_msgs</exec_depend>

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
