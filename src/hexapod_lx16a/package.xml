<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>hexapod_lx16a</name>
  <version>0.1.0</version>
  <description>Real-robot driver of the hexapod robot interface over 18 Hiwonder LX-16A serial bus servos (position feedback, no load, no foot sensors): its protocol written here over pyserial. No MuJoCo: its emulator is hexapod_dynamixel_emulator.lx16a.</description>
  <maintainer email="maintainers@hexapod-reactive.org">Hexapod reactive locomotion maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>hexapod_description</exec_depend>
  <exec_depend>hexapod_dynamixel</exec_depend>
  <exec_depend>hexapod_interface</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>python3-serial</exec_depend>
  <exec_depend>python3-yaml</exec_depend>

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
