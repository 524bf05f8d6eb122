"""Checks of incoming messages (validation, its compiled fast paths validation_kernel; no rclpy) and the
counting and throttled logging of what they refuse (rejects)."""
