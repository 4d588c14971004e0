<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>shipvib_control</name>
  <version>0.1.0</version>
  <description>Signal conditioning and IK (node signal_conditioner); run-level tools: recorder, report, offline.</description>
  <maintainer email="dev@shipvib.invalid">shipvib developers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>visualization_msgs</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>shipvib_common</exec_depend>
  <exec_depend>shipvib_platform</exec_depend>
  <exec_depend>shipvib_waves</exec_depend>
  <exec_depend>shipvib_ship</exec_depend>

  <!-- rosbags and mcap have no rosdep keys: pip-installed from requirements.txt -->
  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
