"""QoS profiles of the graph. Control topics are reliable so that lockstep never loses a tick."""

from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

CONTROL_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=10, reliability=ReliabilityPolicy.RELIABLE,
                         durability=DurabilityPolicy.VOLATILE)
"""Every per-tick topic: /muscle_states, /estimated_joint_states, /muscle_stiffness, ..."""

COMMAND_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1000, reliability=ReliabilityPolicy.RELIABLE,
                         durability=DurabilityPolicy.TRANSIENT_LOCAL)
"""/target_posture: latched, so targets sent before a controller starts still reach it; deep enough to
hold a whole experiment's stamped targets published up front."""

RECORDER_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1000, reliability=ReliabilityPolicy.RELIABLE,
                          durability=DurabilityPolicy.VOLATILE)
"""The recorder's subscriptions: deep, so a burst never drops a message."""
