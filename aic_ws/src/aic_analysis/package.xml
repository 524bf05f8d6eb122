<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>aic_analysis</name>
  <version>0.1.0</version>
  <description>Analysis of the AIC graph's recordings, without rclpy: experiment files, metrics from the bags (read with aic_bags), summaries and figures, several runs side by side, docs/results.md, fault-scenario metrics.</description>
  <maintainer email="aic-dev@example.com">AIC developers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>aic_bags</exec_depend>
  <exec_depend>aic_common</exec_depend>
  <exec_depend>aic_estimator</exec_depend>
  <exec_depend>aic_interfaces</exec_depend>
  <exec_depend>aic_msc</exec_depend>
  <exec_depend>kengoro_description</exec_depend>
  <exec_depend>mujoco</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <test_depend>aic_tools</test_depend>
  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
