"""mcap_recorder: records the graph's topics into an MCAP file as rosbag2 would (profile ros2, CDR).

Subscriptions are raw (serialized CDR bytes, no deserialisation cost). On Ctrl-C / SIGTERM the recorder
first takes every message already queued in its subscriptions (``drain``: until none arrives for
DRAIN_IDLE s, at most DRAIN_TIMEOUT s), then finishes the file (summary written) when the node is
destroyed: a recorder stopped together with the graph still holds every message sent before the stop.

``keep_every`` N > 1 records only every N-th tick of each per-tick topic (all but the latched targets and
/diagnostics): a 14-minute run of the 116-muscle body at 500 Hz would otherwise write some 10 GB. Ticks are
told apart by their stamp (the header stamp, or /clock's time: the first field of every per-tick message),
and a message with the stamp of the one before it is a lockstep re-send, not a tick: re-sends depend on wall
time, so counting them made two identical lockstep runs keep different ticks. N = 1 records every message.

``~/check_matched`` (aic_interfaces/CheckPublishersMatched) answers whether the recorder has matched the
publishers a caller names: a run started before that would lose the first messages of a writer the
recorder has not matched (run_experiment asks before it starts the sim).

Every tick is accounted for (``tick_ledger``): per per-tick topic the ticks recorded and those missing, in
/diagnostics (``missing <topic>``) and, when the file is finished, in its metadata record ``aic_recorder``
with the recorder's own CPU share (process CPU time over wall time from the first message to the close).
In lockstep the recorder is in the handshake: it publishes ``~/recorded`` (builtin_interfaces/Time, the
newest tick every per-tick topic has reached) each time that advances by ``RECORDER_WINDOW_TICKS // 4``
ticks, and the sim (``recorder_progress_topic``) holds its next tick while it is more than
``RECORDER_WINDOW_TICKS`` ahead of it. So no writer's history, nor the recorder's queue, ever holds more
ticks than the recorder has yet to take, however slow the recorder is (a loaded machine) or however long a
lost sample takes to be repaired (a reliable writer resends on its next heartbeat)."""

import dataclasses
import struct
import time

from builtin_interfaces.msg import Time
from rclpy.node import Node
from rclpy.qos import ReliabilityPolicy

from aic_bags.writer import McapBagWriter, qos_metadata_yaml
from aic_common.constants import PER_TICK_TOPICS
from aic_common.node.declaration import declare_parameters, lockstep_parameter
from aic_common.node.diagnostics import DIAGNOSTICS_TOPIC, NodeDiagnostics
from aic_common.node.matching import unmatched_publishers
from aic_common.node.parameters import ParameterSpec
from aic_common.node.qos import (
    COMMAND_QOS,
    RECORDER_PROGRESS_QOS,
    RECORDER_QOS,
    RECORDER_WINDOW_TICKS,
    create_command_subscription,
    recorder_qos,
)
from aic_common.node.robot_node import ROBOT_MODEL
from aic_common.node.spin import spin_node
from aic_common.stamps import ns_to_stamp
from aic_interfaces.srv import CheckPublishersMatched

from .tick_ledger import REFERENCE_TOPIC, TickLedger
from .topics import DEFAULT_RECORDED_TOPICS, LATCHED_TOPICS, RECORDER_PROGRESS_TOPIC, TOPIC_TYPES, import_message_type

TIME_OFFSET = 4
"""Byte offset of the first field (builtin_interfaces/Time: int32 sec, uint32 nanosec) in a serialized
message: after the 4-byte CDR encapsulation header, with no padding before a 4-byte field."""
STAMP = struct.Struct('<iI')
"""That field, little endian: the encapsulation Fast DDS writes here (aic_common.wire.cdr_codec)."""
DRAIN_IDLE = 0.2
"""Wall time (s) without a new message after which the queues count as drained."""
DRAIN_TIMEOUT = 5.0
"""Wall time (s) the drain may take at most (a publisher still running would keep it going)."""
PROGRESS_REPORT_TICKS = RECORDER_WINDOW_TICKS // 4
"""Ticks of progress between two reports on ~/recorded (lockstep): a few reports per window, so the sim is
released well before it reaches the window's end, at one small message per this many ticks."""
METADATA_NAME = 'aic_recorder'
"""The MCAP metadata record with the recorder's accounting (aic_analysis reads it)."""
PARAMETERS = (
    ParameterSpec('output', 'recording.mcap', 'Path of the MCAP file to write (overwritten).', read_only=True),
    ParameterSpec('topics', list(DEFAULT_RECORDED_TOPICS),
                  'Topics to record; each must be in the recorder\'s type table.', read_only=True),
    ParameterSpec('compression', 'zstd', 'Chunk compression.', read_only=True, choices=['zstd', 'lz4', 'none']),
    dataclasses.replace(ROBOT_MODEL, description='Robot description name (unused; every node takes it).'),
    lockstep_parameter('the per-tick topics are taken reliably, every tick recorded; in real '
                       'time best effort, as their writers send them, and a tick the recorder '
                       'falls behind on is lost'),
    ParameterSpec('keep_every', 1, 'Record every N-th tick (by stamp; re-sends are not '
                  'ticks) of the per-tick topics (not of the latched targets and /diagnostics); 1 '
                  'records every message.', unit='ticks', lower=1, upper=100000, read_only=True),
)
"""The parameters this node declares, in order (aic_common.node.parameters)."""
SHARED_PARAMETERS = ()
"""None declared by a base class (the recorder is a plain rclpy node)."""


class McapRecorder(Node):
    def __init__(self, **node_options):
        super().__init__('mcap_recorder', **node_options)
        parameters = declare_parameters(self, PARAMETERS)
        self.output = parameters.output
        self.topics = list(parameters.topics)
        compression = parameters.compression
        lockstep = parameters.lockstep
        tick_qos = recorder_qos(lockstep)
        self.keep_every = parameters.keep_every
        unknown = [t for t in self.topics if t not in TOPIC_TYPES]
        if unknown:
            raise ValueError(f'unknown topics {unknown}; known: {sorted(TOPIC_TYPES)}')
        self.bag = McapBagWriter(self.output, compression=compression)
        self.lockstep = lockstep
        ledger_topics = [t for t in self.topics if t in PER_TICK_TOPICS]
        self.ledger = TickLedger(ledger_topics) if REFERENCE_TOPIC in ledger_topics else None
        """The per-tick topics' ticks, when /muscle_states is recorded (its stamps are the ticks)."""
        self._reported_ns = None
        self._progress_pub = None
        if lockstep and self.ledger is not None:
            self._progress_pub = self.create_publisher(Time, RECORDER_PROGRESS_TOPIC, RECORDER_PROGRESS_QOS)
        self._progress_msg = Time()
        self._first_message = None   # (wall s, process CPU s) at the first message
        self._subscriptions_by_topic = {}
        for topic in self.topics:
            message_type, callback = import_message_type(TOPIC_TYPES[topic]), self._callback_for(topic)
            if topic in LATCHED_TOPICS:
                # The targets latched before the recorder started (on the topic's latched twin), and any
                # client's: recorded once each, on the topic's own channel.
                self.bag.add_topic(topic, TOPIC_TYPES[topic],
                                   qos_metadata_yaml('reliable', 'transient_local', COMMAND_QOS.depth))
                self._subscriptions_by_topic[topic] = create_command_subscription(
                    self, message_type, topic, callback, raw=True)
            else:
                qos = tick_qos if topic != DIAGNOSTICS_TOPIC else RECORDER_QOS
                self.bag.add_topic(topic, TOPIC_TYPES[topic], qos_metadata_yaml(
                    'reliable' if qos.reliability == ReliabilityPolicy.RELIABLE else 'best_effort', 'volatile',
                    qos.depth))
                self._subscriptions_by_topic[topic] = [self.create_subscription(
                    message_type, topic, callback, qos, raw=True)]
        self.create_service(CheckPublishersMatched, '~/check_matched', self._on_check_matched)
        self.diagnostics = NodeDiagnostics(self, counters=self._counters)
        self.get_logger().info(f'recording {len(self.topics)} topics to {self.output}')

    def _on_check_matched(self, request, response):
        if len(request.topic) != len(request.publisher_node):
            response.success = False
            response.message = (f'{len(request.topic)} topics but {len(request.publisher_node)} publisher '
                                 'nodes: expected one node per topic')
            return response
        gaps = unmatched_publishers(self, self._subscriptions_by_topic,
                                    list(zip(request.topic, request.publisher_node)))
        response.success = not gaps
        response.message = f'not yet matched: {gaps}' if gaps else 'matched'
        return response

    def _counters(self) -> dict:
        counters = dict(self.bag.message_counts)
        if self.ledger is not None:
            counters.update({f'missing {topic}': n for topic, n in self.ledger.missing().items()})
        counters['cpu_share'] = f'{self.cpu_share():.3f}'
        return counters

    def cpu_share(self) -> float:
        """The recorder's process CPU time over the wall time since its first message (1.0 = one core)."""
        if self._first_message is None:
            return 0.0
        wall = time.monotonic() - self._first_message[0]
        return (time.process_time() - self._first_message[1]) / wall if wall > 0 else 0.0

    def _account(self, topic: str, data: bytes) -> None:
        """The tick of a per-tick message, in the ledger; in lockstep the progress reported to the sim."""
        seconds, nanoseconds = STAMP.unpack_from(data, TIME_OFFSET)
        if not self.ledger.receive(topic, seconds * 1_000_000_000 + nanoseconds) or self._progress_pub is None:
            return
        progress = self.ledger.progress_ns()
        period = self.ledger.period_ns
        if self._reported_ns is not None and period is not None and \
                progress - self._reported_ns < PROGRESS_REPORT_TICKS * period:
            return
        if progress == self._reported_ns:
            return
        self._reported_ns = progress
        ns_to_stamp(progress, self._progress_msg)
        self._progress_pub.publish(self._progress_msg)

    def _callback_for(self, topic: str):
        every = 1 if topic in LATCHED_TOPICS or topic == DIAGNOSTICS_TOPIC else self.keep_every
        ticks = [0, None]   # distinct stamps seen, the last stamp's bytes
        accounted = self.ledger is not None and topic in self.ledger.topics

        def callback(data: bytes):
            if self._first_message is None:
                self._first_message = (time.monotonic(), time.process_time())
            if accounted:
                self._account(topic, data)
            if every > 1:
                stamp = bytes(data[TIME_OFFSET:TIME_OFFSET + 8])
                if stamp == ticks[1]:
                    return
                ticks[0], ticks[1] = ticks[0] + 1, stamp
                if (ticks[0] - 1) % every:
                    return
            # Receive time on the wall clock, as rosbag2 records; analysis uses the header stamps.
            self.bag.write(topic, data, time.time_ns())
            self.diagnostics.tick()
        return callback

    def drain(self, executor, aborted=lambda: False) -> None:
        """Write what is queued in the subscriptions, until DRAIN_IDLE s pass with nothing new (or
        DRAIN_TIMEOUT, or ``aborted()``: a second Ctrl-C)."""
        deadline = time.monotonic() + DRAIN_TIMEOUT
        idle_since = time.monotonic()
        written = sum(self.bag.message_counts.values())
        while (time.monotonic() < deadline and time.monotonic() - idle_since < DRAIN_IDLE
               and not aborted()):
            executor.spin_once(timeout_sec=0.02)
            now_written = sum(self.bag.message_counts.values())
            if now_written != written:
                written, idle_since = now_written, time.monotonic()

    def close_bag(self) -> None:
        if self.bag.closed:
            return
        self.bag.add_metadata(METADATA_NAME, self.accounting())
        self.bag.close()
        counts = ', '.join(f'{t} {n}' for t, n in self.bag.message_counts.items())
        text = f'wrote {self.output}: {counts}'
        missing = {t: n for t, n in self.ledger.missing().items() if n} if self.ledger is not None else {}
        if missing:
            text += f'; ticks missing: {missing}'
        if self.context.ok():
            self.get_logger().info(text)
        else:  # shut down from outside (ExternalShutdownException): /rosout is gone
            print(f'[mcap_recorder] {text}', flush=True)

    def accounting(self) -> dict:
        """The metadata record (strings, as MCAP's metadata holds): the mode, the recorder's CPU share and,
        per per-tick topic, its ticks recorded and missing."""
        record = {'lockstep': str(self.lockstep).lower(), 'cpu_share': f'{self.cpu_share():.4f}'}
        if self.ledger is not None:
            missing = self.ledger.missing()
            for topic, entry in self.ledger.topics.items():
                record[f'ticks {topic}'] = str(entry.ticks)
                record[f'missing {topic}'] = str(missing[topic])
        return record

    def destroy_node(self):
        self.close_bag()
        return super().destroy_node()


def main(args=None):
    spin_node(McapRecorder, args, drain=True)


if __name__ == '__main__':
    main()
