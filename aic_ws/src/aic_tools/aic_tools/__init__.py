"""Runtime tools next to the graph: the MCAP recorder (it writes with aic_bags) and the posture sender.
``topics``, ``tick_ledger`` and ``posture`` import no rclpy; the ``*_node`` modules are the thin rclpy parts."""
