"""QoS profiles of the graph. Control topics are reliable so that lockstep never loses a tick."""

from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

CONTROL_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1000, reliability=ReliabilityPolicy.RELIABLE,
                         durability=DurabilityPolicy.VOLATILE)
"""Every per-tick topic: /muscle_states, /estimated_joint_states, /muscle_stiffness, ... Publishers always
use it (the recorder must get every message); subscriptions use ``control_subscription_qos``. Deep because
a reliable KEEP_LAST writer drops what its readers have not acknowledged once its history is full: with
10, a recorder busy for a moment at start-up lost the first 0.18 s of a lockstep run (about 90 ticks).
1000 ticks are 2 s at 500 Hz, a few MB for 116 muscles."""

REALTIME_CONTROL_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1,
                                  reliability=ReliabilityPolicy.BEST_EFFORT,
                                  durability=DurabilityPolicy.VOLATILE)
"""A controller's subscription to a per-tick topic in real time: only the newest sample counts. With a deeper
queue a node that falls behind for a moment works through stale ticks, and the delay of every loop through
it grows by the queue's length (measured on the elbow: 5 ticks, 10 ms, enough to make the tension loop
oscillate)."""


def control_subscription_qos(lockstep: bool) -> QoSProfile:
    """Lockstep: reliable and queued, no tick may be lost. Real time: newest only."""
    return CONTROL_QOS if lockstep else REALTIME_CONTROL_QOS

COMMAND_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1000, reliability=ReliabilityPolicy.RELIABLE,
                         durability=DurabilityPolicy.TRANSIENT_LOCAL)
"""/target_posture: latched, so targets sent before a controller starts still reach it; deep enough to
hold a whole experiment's stamped targets published up front."""

RECORDER_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1000, reliability=ReliabilityPolicy.RELIABLE,
                          durability=DurabilityPolicy.VOLATILE)
"""The recorder's subscriptions: deep, so a burst never drops a message."""
