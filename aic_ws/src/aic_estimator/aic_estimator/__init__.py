"""Joint-angle estimation from muscle lengths. ``ekf`` imports no rclpy."""
