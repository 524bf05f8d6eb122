"""The node base and its utilities: the skeleton every node shares (robot_node), parameters as data
(parameters) and their declaration (declaration), QoS (qos), /diagnostics (diagnostics), the hot swap of
the muscle model (model_updates), matching before a start (matching), spinning and shutdown (spin),
composition (composition, component_container)."""
