"""Shared pieces of the AIC nodes. ``sync`` and ``validation`` import no rclpy."""
