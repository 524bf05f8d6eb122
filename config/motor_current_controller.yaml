motor_current_controller:
  ros__parameters:
    robot_model: elbow
    kp: 0.03                    # A/N
    ki: 0.1                     # A/(N s)
    kv: 3.0                     # A/(m/s), velocity damping
    target_time_constant: 0.015 # s, shaping of the target tension
    current_limit: 10.0         # A (driver limit of the elbow module)
    lockstep: true
