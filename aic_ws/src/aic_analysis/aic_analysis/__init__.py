"""Analysis of the graph's recordings: ``experiment`` (experiment files), ``bag`` (reading MCAP bags),
``analysis``, ``compare``, ``results_doc`` and ``fault_metrics``. No module imports rclpy: bags are decoded
with mcap_ros2 from the schemas stored in them."""
