"""Shared pieces of the AIC nodes, in parts that import downwards only:

- ``node``: the node base and its utilities (robot_node, parameters and their declaration, qos,
  diagnostics, model_updates, matching, spin, composition and the component container);
- ``wire``: the wire format (cdr_codec) and the pairing of inputs by stamp (sync);
- ``checks``: validation of incoming messages (validation, validation_kernel) and the refusals' counting (rejects);
- ``timing``: duration statistics and deadlines (durations), process and thread scheduling (scheduling);
- at the ground: ``constants``, ``stamps`` (stamps as nanoseconds), ``ros_domain`` (domain ids reserved for
  one graph at a time) and ``testing`` (nodes driven by a test).

``node`` uses ``wire``, ``checks`` and ``timing``; ``wire`` uses ``checks``; none goes back up. ``wire.sync``,
``checks.validation``, ``node.parameters``, ``stamps`` and ``ros_domain`` import no rclpy."""
