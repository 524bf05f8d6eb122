<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>aic_bags</name>
  <version>0.1.0</version>
  <description>MCAP bags of the AIC graph, without rclpy: writing them the way rosbag2's mcap storage does (the message definitions for the schemas from the ament index, serialized CDR in) and reading them back into numpy time series (decoded with mcap_ros2 from the stored schemas). The recorder, the analysis and the rendering use it.</description>
  <maintainer email="aic-dev@example.com">AIC developers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>ament_index_python</exec_depend>
  <exec_depend>python3-mcap</exec_depend>
  <exec_depend>python3-mcap-ros2-support</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <test_depend>aic_interfaces</test_depend>
  <test_depend>sensor_msgs</test_depend>
  <test_depend>rosgraph_msgs</test_depend>
  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
