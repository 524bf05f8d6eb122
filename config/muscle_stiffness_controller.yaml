muscle_stiffness_controller:
  ros__parameters:
    robot_model: elbow
    tension_bias: 19.6133       # N, 2 kgf
    tension_limit: 490.3        # N, 50 kgf (load cell saturates at 55 kgf)
    stiffness_timeout: 0.1      # s of sim time (real time only)
    lockstep: true
