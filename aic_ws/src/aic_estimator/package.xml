<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>aic_estimator</name>
  <version>0.1.0</version>
  <description>Joint-angle estimator: an extended Kalman filter from muscle lengths and velocities to joint angles and velocities.</description>
  <maintainer email="aic-dev@example.com">AIC developers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>aic_interfaces</exec_depend>
  <exec_depend>aic_common</exec_depend>
  <exec_depend>kengoro_description</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-numba</exec_depend>
  <exec_depend>python3-filterpy</exec_depend>
  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
