"""The robot drawn with its wires coloured by tension (no rclpy): ``colours`` (the tension colour scale),
``scene`` (the actual robot's model for display, its posture from a recording, cameras placed from the
model), ``video`` (an experiment's video and stills from its bags) with ``video_settings`` (fps, speed,
views, panel size), ``tracks`` (the recordings drawn, read with aic_bags), ``frames`` (captions and legend
around the panels) and ``video_writer`` (H.264 through PyAV), ``viewer`` (the sim's live viewer), ``cli``
(``render_experiment``). Nothing is imported here: the GL back-end is chosen when mujoco is first
imported (``cli`` picks EGL for offscreen rendering before that)."""
