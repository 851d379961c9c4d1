<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>hexapod_dynamixel_emulator</name>
  <version>0.1.0</version>
  <description>The hexapod's 18 Dynamixel servos and its foot-force/IMU board on virtual serial ports (ptys), backed by the MuJoCo simulation in real time: what the real driver (hexapod_dynamixel) is tested against; and an LX-16A robot's bus (lx16a.py), hexapod_lx16a's. A robot install does not need it.</description>
  <maintainer email="maintainers@hexapod-reactive.org">Hexapod reactive locomotion maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>hexapod_description</exec_depend>
  <exec_depend>hexapod_dynamixel</exec_depend>
  <exec_depend>hexapod_interface</exec_depend>
  <exec_depend>hexapod_lx16a</exec_depend>
  <exec_depend>hexapod_sim_bridge</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-serial</exec_depend>

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
