<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>kengoro_description</name>
  <version>0.1.0</version>
  <description>Robot description of Kengoro-like tendon-driven musculoskeletal models: joints, muscles, via-point routes (the geometric model), muscle-module specs, the model error of the actual robot, and MJCF generators. Pure Python, no rclpy.</description>
  <maintainer email="aic-dev@example.com">AIC developers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-numba</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>mujoco</exec_depend>
  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
