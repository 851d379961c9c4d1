<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>hexapod_cli</name>
  <version>0.1.0</version>
  <description>The hexapod command: run, sweep, campaign, replay, redrive, report, render, view, info, recover, params, conformance; topic, param, service and node on a live run.</description>
  <maintainer email="maintainers@hexapod-reactive.org">Hexapod reactive locomotion maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>hexapod_bringup</exec_depend>
  <exec_depend>hexapod_conformance</exec_depend>
  <exec_depend>hexapod_description</exec_depend>
  <exec_depend>hexapod_dynamixel</exec_depend>
  <exec_depend>hexapod_experiment</exec_depend>
  <exec_depend>hexapod_interface</exec_depend>
  <exec_depend>hexapod_recording</exec_depend>
  <exec_depend>hexapod_studies</exec_depend>
  <exec_depend>hexapod_teleop</exec_depend>
  <exec_depend>hexapod_viewing</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>
  <exec_depend>rclpy</exec_depend>

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
