"""Shared pieces of the AIC nodes. ``sync``, ``validation``, ``ros_domain`` and ``parameters`` import no rclpy."""
