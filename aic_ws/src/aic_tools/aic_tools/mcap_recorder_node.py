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
recorder has not matched (run_experiment asks before it starts the sim)."""

import time

from rclpy.node import Node
from rclpy.qos import ReliabilityPolicy

from aic_common.diagnostics import DIAGNOSTICS_TOPIC, NodeDiagnostics
from aic_common.node_utils import declare, declare_lockstep, spin_node, unmatched_publishers
from aic_interfaces.srv import CheckPublishersMatched
from aic_common.qos import COMMAND_QOS, RECORDER_QOS, create_command_subscription, recorder_qos
from aic_common.robot_node import declare_robot_model

from .mcap_bag import McapBagWriter, qos_metadata_yaml
from .topics import DEFAULT_RECORDED_TOPICS, LATCHED_TOPICS, TOPIC_TYPES, import_message_type

TIME_OFFSET = 4
"""Byte offset of the first field (builtin_interfaces/Time: int32 sec, uint32 nanosec) in a serialized
message: after the 4-byte CDR encapsulation header, with no padding before a 4-byte field."""
DRAIN_IDLE = 0.2
"""Wall time (s) without a new message after which the queues count as drained."""
DRAIN_TIMEOUT = 5.0
"""Wall time (s) the drain may take at most (a publisher still running would keep it going)."""


class McapRecorder(Node):
    def __init__(self, **node_options):
        super().__init__('mcap_recorder', **node_options)
        self.output = declare(self, 'output', 'recording.mcap', 'Path of the MCAP file to write (overwritten).',
                              read_only=True)
        self.topics = list(declare(self, 'topics', list(DEFAULT_RECORDED_TOPICS),
                                   'Topics to record; each must be in the recorder\'s type table.',
                                   read_only=True))
        compression = declare(self, 'compression', 'zstd', 'Chunk compression.', read_only=True,
                              choices=['zstd', 'lz4', 'none'])
        declare_robot_model(self, 'Robot description name (unused; every node takes it).')
        lockstep = declare_lockstep(self, 'the per-tick topics are taken reliably, every tick recorded; in real '
                                    'time best effort, as their writers send them, and a tick the recorder '
                                    'falls behind on is lost')
        tick_qos = recorder_qos(lockstep)
        self.keep_every = declare(self, 'keep_every', 1, 'Record every N-th tick (by stamp; re-sends are not '
                                  'ticks) of the per-tick topics (not of the latched targets and /diagnostics); 1 '
                                  'records every message.', 1, 100000,
                                  read_only=True)
        unknown = [t for t in self.topics if t not in TOPIC_TYPES]
        if unknown:
            raise ValueError(f'unknown topics {unknown}; known: {sorted(TOPIC_TYPES)}')
        self.bag = McapBagWriter(self.output, compression=compression)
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
        self.diagnostics = NodeDiagnostics(self, counters=lambda: dict(self.bag.message_counts))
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

    def _callback_for(self, topic: str):
        every = 1 if topic in LATCHED_TOPICS or topic == DIAGNOSTICS_TOPIC else self.keep_every
        ticks = [0, None]   # distinct stamps seen, the last stamp's bytes

        def callback(data: bytes):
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
        self.bag.close()
        counts = ', '.join(f'{t} {n}' for t, n in self.bag.message_counts.items())
        text = f'wrote {self.output}: {counts}'
        if self.context.ok():
            self.get_logger().info(text)
        else:  # shut down from outside (ExternalShutdownException): /rosout is gone
            print(f'[mcap_recorder] {text}', flush=True)

    def destroy_node(self):
        self.close_bag()
        return super().destroy_node()


def main(args=None):
    spin_node(McapRecorder, args, drain=True)


if __name__ == '__main__':
    main()
