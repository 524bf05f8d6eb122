# Joint-angle EKF (aic_estimator joint_angle_ekf). polynomial_file is set by the launcher
# ('' = fit the muscle polynomials from the geometric model at start-up).
joint_angle_ekf:
  ros__parameters:
    robot_model: elbow
    length_noise: 0.001         # m, std of the muscle length measurement (encoder + model error)
    velocity_noise: 0.01        # m/s, std of the muscle velocity measurement
    acceleration_noise: 50.0    # rad/s^2, std of the white joint acceleration of the process model
    initial_angle_std: 0.05     # rad, start uncertainty (the robot starts at the calibration posture)
    initial_velocity_std: 0.1   # rad/s
