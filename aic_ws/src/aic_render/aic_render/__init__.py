"""The robot drawn with its wires coloured by tension (no rclpy): ``colours`` (the tension colour scale),
``scene`` (the actual robot's model for display, its posture from a recording, cameras placed from the
model), ``video`` (an experiment's video and stills from its bags), ``viewer`` (the sim's live viewer),
``cli`` (``render_experiment``). Nothing is imported here: the GL back-end is chosen when mujoco is first
imported (``cli`` picks EGL for offscreen rendering before that)."""
