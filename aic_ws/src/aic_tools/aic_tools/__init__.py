"""Runtime tools next to the graph: the MCAP recorder and the posture sender. ``topics``,
``msg_definition``, ``mcap_bag`` and ``posture`` import no rclpy; the ``*_node`` modules are the thin rclpy
parts."""
