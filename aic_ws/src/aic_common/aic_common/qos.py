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
"""/target_posture as our tools publish it: latched, so targets sent before a controller starts (or
restarts) still reach it; deep enough to hold a whole experiment's stamped targets published up front.
Subscribers take it with ``create_command_subscription``, which also takes any client's volatile
commands."""

VOLATILE_COMMAND_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1000,
                                  reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.VOLATILE)
"""The second subscription of a command topic: a TRANSIENT_LOCAL reader does not match a VOLATILE writer
(the messages are dropped), and rclpy's default publisher, `ros2 topic pub`, rqt and most users' nodes
publish volatile. A volatile reader matches writers of both durabilities."""


class DuplicateFilter:
    """Admits each message once, by (source timestamp, publication sequence number) of its MessageInfo: a
    latched writer's live messages reach both of a command topic's subscriptions. Remembers the last
    ``capacity`` keys (the duplicate arrives within the same few callbacks)."""

    def __init__(self, capacity: int = 4096):
        self.capacity = capacity
        self._keys = {}

    def admit(self, source_timestamp: int, sequence_number: int) -> bool:
        key = (source_timestamp, sequence_number)
        if key in self._keys:
            return False
        self._keys[key] = None
        if len(self._keys) > self.capacity:
            del self._keys[next(iter(self._keys))]
        return True


def create_command_subscription(node, msg_type, topic: str, callback, depth: int = COMMAND_QOS.depth,
                                raw: bool = False):
    """Subscribe ``callback(msg)`` to a command topic with both durabilities (latched history from our
    tools, live commands from any client), each message once. Returns the two subscriptions."""
    duplicates = DuplicateFilter(capacity=max(4096, 4 * depth))

    def on_message(msg, info):
        if duplicates.admit(info['source_timestamp'], info['publication_sequence_number']):
            callback(msg)
    return [node.create_subscription(msg_type, topic, on_message,
                                     QoSProfile(history=qos.history, depth=depth, reliability=qos.reliability,
                                                durability=qos.durability), raw=raw)
            for qos in (COMMAND_QOS, VOLATILE_COMMAND_QOS)]

RECORDER_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1000, reliability=ReliabilityPolicy.RELIABLE,
                          durability=DurabilityPolicy.VOLATILE)
"""The recorder's subscriptions: deep, so a burst never drops a message."""
