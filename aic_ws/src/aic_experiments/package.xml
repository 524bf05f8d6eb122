<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>aic_experiments</name>
  <version>0.1.0</version>
  <description>Orchestration of the AIC graph: starts graphs and measures them. Experiment runner, fault scenarios, the benchmark and its DDS relay chain.</description>
  <maintainer email="aic-dev@example.com">AIC developers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>aic_interfaces</exec_depend>
  <exec_depend>aic_common</exec_depend>
  <exec_depend>kengoro_description</exec_depend>
  <exec_depend>kengoro_sim</exec_depend>
  <exec_depend>aic_estimator</exec_depend>
  <exec_depend>aic_controller</exec_depend>
  <exec_depend>aic_msc</exec_depend>
  <exec_depend>aic_tools</exec_depend>
  <exec_depend>aic_analysis</exec_depend>
  <exec_depend>aic_render</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <test_depend>aic_bags</test_depend>
  <test_depend>python3-mcap</test_depend>
  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
