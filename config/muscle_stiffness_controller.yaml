muscle_stiffness_controller:
  ros__parameters:
    robot_model: elbow
    stiffness_timeout: 0.1      # s of sim time (real time only)
