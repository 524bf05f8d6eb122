"""Timing: duration statistics and deadlines (durations; no rclpy), and the scheduling of a node's
process and threads, SCHED_FIFO and CPU affinity (scheduling)."""
