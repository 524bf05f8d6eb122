# Geometric model server (aic_controller geometric_model_server): the exact straight-segment model.
# Only the robot is set here: every parameter has its one default, range and description in the node's
# declare() calls (`ros2 param describe <node> <name>` shows them). Add a line to change one.
geometric_model_server:
  ros__parameters:
    robot_model: elbow
