"""Antagonist inhibition control and the joint space control baseline. ``inhibition``, ``targets`` and
``joint_space`` import no rclpy."""
