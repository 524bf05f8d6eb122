# Joint-angle EKF (aic_estimator joint_angle_ekf).
# Only the robot is set here: every parameter has its one default, range and description in the node's
# declare() calls (`ros2 param describe <node> <name>` shows them). Add a line to change one.
joint_angle_ekf:
  ros__parameters:
    robot_model: elbow
