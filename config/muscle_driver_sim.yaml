# The simulated muscle-module drivers (kengoro_sim muscle_driver_sim).
# Only the robot is set here: every parameter has its one default, range and description in the node's
# declare() calls (`ros2 param describe <node> <name>` shows them). Add a line to change one.
muscle_driver_sim:
  ros__parameters:
    robot_model: elbow
    # control_rate: 500.0         # Hz, the control tick rate of the whole graph
