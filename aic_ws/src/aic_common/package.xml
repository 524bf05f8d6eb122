<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>aic_common</name>
  <version>0.1.0</version>
  <description>Shared pieces of the AIC nodes and tools: QoS profiles, stamp pairing for lockstep, input validation, parameter declaration, and the ROS domain ids reserved for one graph at a time (tests, experiments).</description>
  <maintainer email="aic-dev@example.com">AIC developers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>
  <exec_depend>aic_interfaces</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>kengoro_description</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
