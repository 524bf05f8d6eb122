# Joint space control baseline (aic_controller joint_space_controller). polynomial_file is set by the
# launcher ('' = fit at start-up).
joint_space_controller:
  ros__parameters:
    robot_model: elbow
    kp: 20.0                    # N m/rad
    kd: 1.0                     # N m s/rad
