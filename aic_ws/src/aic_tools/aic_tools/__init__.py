"""Tools around the AIC graph. ``topics``, ``msg_definition``, ``mcap_bag``, ``bag``, ``experiment``,
``posture`` and ``analysis`` import no rclpy; the ``*_node`` modules and ``experiment_runner`` are the
thin rclpy parts."""
