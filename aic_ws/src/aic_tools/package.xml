<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>aic_tools</name>
  <version>0.1.0</version>
  <description>Runtime tools a user runs next to the AIC graph: the MCAP recorder (and the topic table it records; it writes with aic_bags) and the posture sender.</description>
  <maintainer email="aic-dev@example.com">AIC developers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>aic_interfaces</exec_depend>
  <exec_depend>aic_common</exec_depend>
  <exec_depend>aic_bags</exec_depend>
  <exec_depend>kengoro_description</exec_depend>
  <test_depend>python3-mcap</test_depend>
  <test_depend>python3-mcap-ros2-support</test_depend>
  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
