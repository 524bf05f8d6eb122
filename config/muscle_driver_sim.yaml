# Parameters of kengoro_sim/muscle_driver_sim (the simulated muscle-module drivers).
muscle_driver_sim:
  ros__parameters:
    robot_model: elbow            # kengoro_description model
    control_rate: 500.0           # Hz, control tick rate
    physics_timestep: 0.0005      # s, physics substep (the control period must be a whole number of them)
    model_error_scale: 1.0        # actual robot's deviation from the geometric model (0 = identical)
    sensor_seed: 0                # seed of the load-cell noise
    lockstep_resend_period: 0.5   # s of wall time, re-publish the waited-on tick (lockstep)
    autostart: true               # false: wait for ~/start
    command_timeout: 0.5          # s of wall time (real time): no valid command this long -> safe hold
