# Antagonist inhibition controller (aic_controller antagonist_inhibition).
# Only the robot is set here: every parameter has its one default, range and description in the node's
# declare() calls (`ros2 param describe <node> <name>` shows them). Add a line to change one.
antagonist_inhibition:
  ros__parameters:
    robot_model: elbow
    # mode: jaic                # jaic (the paper's rule) | jaic_intent | jaic_load | jaic_ls | jaic_ff | jaic_predict | maic | msc: docs/jaic_decision.md, docs/load_sharing.md
