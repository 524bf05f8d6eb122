# mcap_recorder: records the graph's topics (output is set on the command line by launch_graph.sh --record).
mcap_recorder:
  ros__parameters:
    compression: zstd
    topics:
      - /muscle_states
      - /ground_truth/joint_states
      - /estimated_joint_states
      - /target_posture
      - /muscle_stiffness
      - /muscle_tension_targets
      - /muscle_commands
      - /clock
      - /diagnostics
