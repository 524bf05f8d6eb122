"""MCAP bags of the graph, without rclpy: ``msg_definition`` (the message definitions rosbag2 stores as
schemas, from the ament index), ``writer`` (writing a bag as rosbag2's mcap storage does, from serialized
CDR) and ``reader`` (a bag read back into numpy time series). The recorder (aic_tools), the analysis
(aic_analysis) and the rendering (aic_render) use it; it uses none of them."""
