"""Constants that more than one node needs, each defined once. No rclpy."""

MUSCLE_LENGTH_UNCERTAINTY = 1e-3
"""m: standard deviation of a muscle length reading as the estimator sees it, the encoder together with
the geometric model's error (the EKF's ``length_noise``). The same number sizes jaic_intent's band: an
error theta_target - theta that would change no muscle length by more than this is inside the estimate's
own uncertainty."""
