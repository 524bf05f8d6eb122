motor_current_controller:
  ros__parameters:
    robot_model: elbow
    kp: 0.03                    # A/N
    ki: 0.1                     # A/(N s)
    kv: 3.0                     # A/(m/s), velocity damping
    target_time_constant: 0.015 # s, shaping of the target tension
    kw: 10.0                    # A/(m/s), braking on winding in faster than max_winding_speed
    max_winding_speed: 0.1      # m/s, slack take-up speed limit
    current_limit: 10.0         # A (driver limit of the elbow module)
    target_timeout: 0.1         # s of sim time (real time only): older targets -> fallback_tension
