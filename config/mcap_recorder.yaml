# MCAP recorder (aic_tools mcap_recorder); launch_graph.sh --record sets output. Without `topics` it records
# every topic of the graph (aic_tools.topics.TOPIC_TYPES). Every parameter has its one default, range and
# description in the node's declare() calls (`ros2 param describe mcap_recorder <name>` shows them); add
# a line to change one, e.g. `keep_every: 10` (one tick in ten, by stamp).
mcap_recorder:
  ros__parameters: {}
