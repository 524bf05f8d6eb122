"""Shared pieces of the AIC nodes. ``sync``, ``validation`` and ``ros_domain`` import no rclpy."""
