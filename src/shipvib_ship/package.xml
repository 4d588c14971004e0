<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>shipvib_ship</name>
  <version>0.1.0</version>
  <description>Ship hull, hydrostatics, wave forces and 6-DOF integrator; node ship_motion.</description>
  <maintainer email="dev@shipvib.invalid">shipvib developers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>shipvib_common</exec_depend>
  <!-- hydrodynamic databases (netCDF via xarray); Capytaine only to regenerate them (requirements.txt) -->
  <exec_depend>python3-xarray</exec_depend>
  <exec_depend>python3-pandas</exec_depend>
  <exec_depend>python3-netcdf4</exec_depend>

  <test_depend>python3-scipy</test_depend>
  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
