"""Muscle stiffness control and motor current control. ``stiffness_law`` and ``current_law`` import no
rclpy; the node modules are thin wrappers around them."""
