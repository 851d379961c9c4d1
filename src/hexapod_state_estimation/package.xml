<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>hexapod_state_estimation</name>
  <version>0.1.0</version>
  <description>Leg-inertial odometry for the hexapod: the torso's attitude from the IMU, its velocity and position from the kinematics of the feet in contact, fused in a Kalman filter; nav_msgs/Odometry on /odom (REP-105's odom -> base_link) from the robot interface alone.</description>
  <maintainer email="maintainers@hexapod-reactive.org">Hexapod reactive locomotion maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>hexapod_description</exec_depend>
  <exec_depend>hexapod_interface</exec_depend>
  <exec_depend>hexapod_leg_controller</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <!-- filterpy (pip, requirements/python.txt): only the test that holds kalman.py to it -->

  <test_depend>python3-pytest</test_depend>
  <test_depend>python3-scipy</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
