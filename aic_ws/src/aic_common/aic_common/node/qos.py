"""QoS profiles of the graph. Control topics are reliable so that lockstep never loses a tick."""

import time

from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from rclpy.serialization import deserialize_message

CONTROL_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1000, reliability=ReliabilityPolicy.RELIABLE,
                         durability=DurabilityPolicy.VOLATILE)
"""Every per-tick topic in lockstep: /muscle_states, /estimated_joint_states, /muscle_stiffness, ...
Publishers take ``control_publisher_qos``, subscriptions ``control_subscription_qos``. Deep because a
reliable KEEP_LAST writer drops what its readers have not acknowledged once its history is full: with 10, a
recorder busy for a moment at start-up lost the first 0.18 s of a lockstep run (about 90 ticks). 1000
ticks are 2 s at 500 Hz, a few MB for 116 muscles."""

REALTIME_PUBLISHER_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=5,
                                    reliability=ReliabilityPolicy.BEST_EFFORT,
                                    durability=DurabilityPolicy.VOLATILE)
"""A per-tick writer in real time: ROS's sensor-data profile (rclpy's ``qos_profile_sensor_data``). A sample
that arrives late is worth nothing there, and a reliable writer keeps resending to a reader that has died
or fallen behind. Its readers must be best effort too (a reliable reader does not match a best-effort
writer); ``OBSERVER_QOS`` matches both."""

OBSERVER_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1000, reliability=ReliabilityPolicy.BEST_EFFORT,
                          durability=DurabilityPolicy.VOLATILE)
"""A tool watching a per-tick topic without taking part in the tick (tests, runners, the real-time
recorder): best effort, so it matches the writers of both modes and never holds one back, and deep, so a
burst it is slow to take stays queued."""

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


def control_publisher_qos(lockstep: bool) -> QoSProfile:
    """Lockstep: reliable and deep, every reader gets every tick. Real time: the sensor-data profile."""
    return CONTROL_QOS if lockstep else REALTIME_PUBLISHER_QOS


def recorder_qos(lockstep: bool) -> QoSProfile:
    """The recorder's per-tick subscriptions: reliable in lockstep (a bag of every tick), best effort in real
    time (what arrives; the analysis reports the ticks missing)."""
    return RECORDER_QOS if lockstep else OBSERVER_QOS

COMMAND_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1000, reliability=ReliabilityPolicy.RELIABLE,
                         durability=DurabilityPolicy.TRANSIENT_LOCAL)
"""The writers of our tools on a command topic and its latched twin (``CommandPublisher``): latched, so that
targets sent before a controller starts (or restarts) still reach it. A tool that publishes more up front
deepens its writers to their number (run_experiment: the learning run's 4920). Subscribers take them with
``create_command_subscription``: every message, however many (``command_subscription_qos``), and any
client's volatile commands."""

LATCHED_SUFFIX = '/latched'
"""A command topic's latched twin is the topic's name with this appended: ``/target_posture/latched``."""


def latched_topic(topic: str) -> str:
    """The latched twin of a command topic: only our tools publish there, TRANSIENT_LOCAL."""
    return topic.rstrip('/') + LATCHED_SUFFIX


def command_qos(count: int) -> QoSProfile:
    """COMMAND_QOS for a writer that publishes ``count`` commands up front: deepened to keep them all for a
    subscriber that starts later."""
    return QoSProfile(history=COMMAND_QOS.history, depth=max(COMMAND_QOS.depth, count),
                      reliability=COMMAND_QOS.reliability, durability=COMMAND_QOS.durability)


class CommandPublisher:
    """Our tools' writer of a command topic: each message goes to ``topic``, where every client, viewer and
    recorder sees it, and to its latched twin ``latched_topic(topic)``, whose history reaches a controller
    that starts later. Both writers are COMMAND_QOS (deepened to ``count``). Why two topics: a node's
    TRANSIENT_LOCAL reader on the command topic itself would not match a VOLATILE writer, and every such
    writer (rclpy's default, `ros2 topic pub`, rqt) then logs "requesting incompatible QoS. No messages will
    be sent to it", which reads as a dropped command; on the twin only TRANSIENT_LOCAL writers exist."""

    def __init__(self, node, msg_type, topic: str, count: int = 0):
        self._node = node
        qos = command_qos(count)
        self.topic_name = topic
        self.publishers = [node.create_publisher(msg_type, name, qos) for name in (topic, latched_topic(topic))]

    def publish(self, message) -> None:
        for publisher in self.publishers:
            publisher.publish(message)

    def get_subscription_count(self) -> int:
        """Subscriptions matched on the command topic itself (a controller has one there)."""
        return self.publishers[0].get_subscription_count()

    def wait_for_all_acked(self, timeout) -> bool:
        """Every matched subscriber of both topics acknowledged every message (``timeout``: a Duration)."""
        return all([publisher.wait_for_all_acked(timeout) for publisher in self.publishers])

    def destroy(self) -> None:
        for publisher in self.publishers:
            self._node.destroy_publisher(publisher)


def command_subscription_qos(durability: DurabilityPolicy) -> QoSProfile:
    """A command topic's subscription: reliable and KEEP_ALL, whatever the writer's depth. A KEEP_LAST reader
    keeps at most its depth of what it has not yet taken: a 1000-deep reader of 5000 targets latched before
    it spun got the last 1000 (measured: docs/notebook.md), and which ones a reader that spins while they arrive
    loses depends on its speed, so a lockstep run with more targets than the depth (the learning run's
    4920) lost about half of them, differently in each run. A reliable KEEP_ALL reader acknowledges only
    what it has stored; the writer keeps and resends the rest (history is no part of QoS matching)."""
    return QoSProfile(history=HistoryPolicy.KEEP_ALL, reliability=ReliabilityPolicy.RELIABLE, durability=durability)


RECORDER_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1000, reliability=ReliabilityPolicy.RELIABLE,
                          durability=DurabilityPolicy.VOLATILE)
"""The recorder's subscriptions: deep, so a burst never drops a message."""

RECORDER_WINDOW_TICKS = CONTROL_QOS.depth // 5
"""Lockstep with a recorder: the sim runs at most this many ticks ahead of the newest tick the recorder holds
on every per-tick topic (it holds its next tick until the recorder reports). Below the writers' and the
recorder's history depth (CONTROL_QOS, RECORDER_QOS: 1000), so that nothing the recorder has yet to take is
ever overwritten. Without it the recorder trailed the graph unbounded, and bags lost 43-643 ticks of one
topic (elbow, arm; none on the body). That fits a reliable writer that repairs a lost sample on a later
heartbeat (Fast DDS: every 3 s) while it publishes 400-550 small messages a second into a keep-last 1000
history, but the loss was not reproduced on this machine to prove it. A fifth of the depth leaves room for a
slow recorder's queue and costs the lockstep rate nothing measurable while the recorder keeps up
(docs/notebook.md, "The recorder in the lockstep handshake")."""

RECORDER_PROGRESS_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=10, reliability=ReliabilityPolicy.RELIABLE,
                                   durability=DurabilityPolicy.VOLATILE)
"""The recorder's progress reports to the sim (lockstep): reliable, as the sim waits on them; only the
newest counts."""


class TwinFilter:
    """Admits each message of a command topic once although our tools send each on the topic and on its
    latched twin (``CommandPublisher``), so it reaches both subscriptions. A message is a twin (dropped)
    when the same serialized bytes arrived on the *other* subscription within ``window`` s and were not yet
    matched; repeats on one subscription are always admitted (a client may send the same command twice). The
    MessageInfo's sequence numbers would be exact, but the EventsExecutor of these wheels fails on callbacks
    that take it ("null argument to internal routine"). A wrong match needs identical bytes, stamp included:
    the same command again, so dropping it changes nothing."""

    def __init__(self, window: float = 5.0, capacity: int = 4096):
        self.window = window
        self.capacity = capacity
        self._pending = ({}, {})   # per subscription: serialized bytes -> arrival times (s) not yet matched

    def admit(self, subscription: int, key: bytes, now: float) -> bool:
        """``subscription`` 0 or 1, ``key`` the message's serialized bytes, ``now`` a monotonic time (s)."""
        other = self._pending[1 - subscription].get(key)
        while other and now - other[0] > self.window:
            other.pop(0)
        if other:
            other.pop(0)
            return False
        mine = self._pending[subscription]
        mine.setdefault(key, []).append(now)
        if len(mine) > self.capacity:
            del mine[next(iter(mine))]
        return True


def create_command_subscription(node, msg_type, topic: str, callback, raw: bool = False):
    """Subscribe ``callback(msg)`` to a command topic: VOLATILE on ``topic`` (any client's commands, whatever
    its durability; no writer finds this reader incompatible) and TRANSIENT_LOCAL on its latched twin (the
    history our tools' ``CommandPublisher`` latched before this node started), each message once
    (``TwinFilter``: our tools send each on both). Both subscriptions take the serialized bytes, which are
    the twins' key (rclpy's serialize_message of a received message appends stray bytes, so a typed message
    is no key); ``raw`` False deserializes what is admitted. Returns the two subscriptions, the latched
    twin's first."""
    twins = TwinFilter()

    def on_message(subscription):
        def deliver(data: bytes):
            if twins.admit(subscription, data, time.monotonic()):
                callback(data if raw else deserialize_message(data, msg_type))
        return deliver
    return [node.create_subscription(msg_type, name, on_message(index), command_subscription_qos(durability),
                                     raw=True)
            for index, (name, durability) in enumerate(((latched_topic(topic), DurabilityPolicy.TRANSIENT_LOCAL),
                                                        (topic, DurabilityPolicy.VOLATILE)))]
