<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>aic_render</name>
  <version>0.1.0</version>
  <description>The actual robot drawn by MuJoCo with every wire coloured by its load-cell tension, without rclpy: an experiment's video (one panel per controller, at the same sim time) and a still per phase, rendered offscreen (EGL) from the bags after the run; the live passive viewer the sim opens with --viewer.</description>
  <maintainer email="aic-dev@example.com">AIC developers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>aic_analysis</exec_depend>
  <exec_depend>aic_bags</exec_depend>
  <exec_depend>aic_common</exec_depend>
  <exec_depend>kengoro_description</exec_depend>
  <exec_depend>mujoco</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-pil</exec_depend>
  <exec_depend>python3-av</exec_depend>
  <exec_depend>libegl1</exec_depend>
  <exec_depend>libgl1-mesa-dri</exec_depend>
  <test_depend>aic_tools</test_depend>
  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
