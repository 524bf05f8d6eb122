"""Thin rclpy helpers shared by the nodes: parameter declaration with descriptors and ranges, throttled
rejection logging, and the Jazzy spin/shutdown idiom."""

import signal

import rclpy
from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor
from rclpy.executors import ExternalShutdownException
from rclpy.signals import SignalHandlerOptions

WAKE_PERIOD = 0.1
"""Wall time (s) between wake-ups of an idle node, so that a SIGTERM is acted on promptly."""


def declare(node, name: str, default, description: str, lower=None, upper=None, read_only=False,
            choices=None):
    """Declare one parameter with a descriptor (range for numbers, allowed values in the description for
    choices) and return its value. A value outside the range fails at start-up, as rclpy enforces it."""
    descriptor = ParameterDescriptor(description=description, read_only=read_only)
    if choices is not None:
        descriptor.additional_constraints = 'one of: ' + ', '.join(map(str, choices))
    if isinstance(default, bool):
        pass
    elif isinstance(default, int) and (lower is not None or upper is not None):
        descriptor.integer_range = [IntegerRange(from_value=int(lower), to_value=int(upper), step=1)]
    elif isinstance(default, float) and (lower is not None or upper is not None):
        descriptor.floating_point_range = [FloatingPointRange(from_value=float(lower), to_value=float(upper),
                                                              step=0.0)]
    value = node.declare_parameter(name, default, descriptor).value
    if choices is not None and value not in choices:
        raise ValueError(f'parameter {name}={value!r} must be one of {choices}')
    return value


class RejectCounter:
    """Counts refused inputs per topic and logs each reason at most once per ``period`` seconds."""

    def __init__(self, node, period: float = 2.0):
        self._node = node
        self._period = period
        self.counts = {}

    def reject(self, topic: str, reason: str) -> None:
        self.counts[topic] = self.counts.get(topic, 0) + 1
        self._node.get_logger().error(f'rejected {topic}: {reason} ({self.counts[topic]} rejected so far)',
                                      throttle_duration_sec=self._period)


def unmatched_subscriptions(node, publishers, required_nodes=()) -> str:
    """What keeps ``publishers`` from reaching their subscribers: topics with fewer matched readers than
    ``node``'s graph shows subscriptions ('topic (matched of known)'), and nodes of ``required_nodes`` that
    ``node`` does not yet see subscribed to a topic ('topic: no <name>'); '' when nothing. A node that
    starts a run on request checks this first: a recorder not yet discovered, or discovered but not yet
    matched, would miss the first messages."""
    gaps = []
    for publisher in publishers:
        topic = publisher.topic_name
        subscribers = {info.node_name for info in node.get_subscriptions_info_by_topic(topic)}
        gaps += [f'{topic}: no {name}' for name in required_nodes if name not in subscribers]
        known = node.count_subscribers(topic)
        matched = publisher.get_subscription_count()
        if matched < known:
            gaps.append(f'{topic} ({matched} of {known})')
    return ', '.join(gaps)


def _sigterm_as_keyboard_interrupt(signum, frame):
    raise KeyboardInterrupt


def spin_node(node_class, args=None, drain=False) -> None:
    """Run a node until Ctrl-C or SIGTERM, then clean up (the Jazzy idiom).

    rclpy's own SIGTERM handling sometimes left spin blocked in its wait set (seen with rclpy 7.1 on
    Jazzy): the node never stopped, and a recorder never finished its bag. So rclpy handles SIGINT only,
    SIGTERM becomes a KeyboardInterrupt in Python, and a timer wakes an idle node every WAKE_PERIOD so that
    Python gets to run the handler.

    ``drain``: rclpy handles no signal at all (SIGINT too is a KeyboardInterrupt), so the context is still
    up after the stop and ``node.drain()`` can take what is already queued in its subscriptions before the
    node is destroyed (the recorder: every message up to the stop ends in the file)."""
    options = SignalHandlerOptions.NO if drain else SignalHandlerOptions.SIGINT
    rclpy.init(args=args, signal_handler_options=options)
    signal.signal(signal.SIGTERM, _sigterm_as_keyboard_interrupt)
    if drain:
        signal.signal(signal.SIGINT, _sigterm_as_keyboard_interrupt)
    node = None
    try:
        node = node_class()
        node.create_timer(WAKE_PERIOD, lambda: None)
        rclpy.spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        if drain and node is not None and rclpy.ok():
            try:
                node.drain()
            except KeyboardInterrupt:
                pass  # a second Ctrl-C: stop draining, still finish cleanly
    finally:
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()
