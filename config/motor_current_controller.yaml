# Tension to motor current (aic_msc motor_current_controller).
# Only the robot is set here: every parameter has its one default, range and description in the node's
# declare() calls (`ros2 param describe <node> <name>` shows them). Add a line to change one.
motor_current_controller:
  ros__parameters:
    robot_model: elbow
