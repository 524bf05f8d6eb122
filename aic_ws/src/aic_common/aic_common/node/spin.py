"""Spinning a node, or several in one process, and shutting it down: the executor every node turns,
stop requests by signal, the flush of the last messages (the Jazzy spin/shutdown idiom)."""

import os
import signal
import time

import rclpy
from rclpy.duration import Duration
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.signals import SignalHandlerOptions

EXECUTOR_VARIABLE = 'AIC_EXECUTOR'
"""Environment variable choosing every node's executor: ``events`` (rclpy.experimental.EventsExecutor, in
C++: no wait set rebuilt in Python per callback) or ``single`` (rclpy's SingleThreadedExecutor)."""

DEFAULT_EXECUTOR = 'events'
"""Measured (docs/notebook.md, Performance): with every process on it the bare relay chain at 116 muscles
runs 681 instead of 462 ticks/s, the elbow graph 456 instead of 242 in lockstep and misses 32 instead of 86 %
of its ticks at 500 Hz; the test suite passes on either. ``AIC_EXECUTOR=single`` goes back to rclpy's
default executor (the EventsExecutor is still in rclpy.experimental on Jazzy)."""

WAKE_PERIOD = 0.1
"""Wall time (s) an idle node waits at most before it looks at a stop request (Ctrl-C, SIGTERM)."""


class StopRequest:
    """A signal handler that only counts: SIGINT and SIGTERM set ``count`` and the spin loop ends at its
    next turn. Raising KeyboardInterrupt from the handler instead (as Python does by default) can land in the
    middle of any callback: in the recorder it cut an MCAP record in half and left an unreadable chunk."""

    def __init__(self):
        self.count = 0

    def __call__(self, signum, frame):
        self.count += 1

    def install(self) -> None:
        for signum in (signal.SIGINT, signal.SIGTERM):
            signal.signal(signum, self)


def make_executor(kind: str = None, context=None):
    """The executor named by ``kind`` or $AIC_EXECUTOR (``single`` or ``events``), on ``context`` (None:
    the default context)."""
    kind = kind or os.environ.get(EXECUTOR_VARIABLE, '').strip() or DEFAULT_EXECUTOR
    if kind == 'single':
        return SingleThreadedExecutor(context=context)
    if kind == 'events':
        from rclpy.experimental import EventsExecutor
        return EventsExecutor(context=context)
    raise ValueError(f'{EXECUTOR_VARIABLE} must be single or events, not {kind!r}')


FLUSH_TIMEOUT = 2.0
"""s: how long a stopping node waits, over all its publishers, for its reliable readers to acknowledge what
it sent (``flush_publishers``); a reader that died never does."""


def flush_publishers(node, timeout: float = FLUSH_TIMEOUT) -> bool:
    """Wait until every reliable reader has acknowledged what ``node``'s publishers sent (best-effort
    publishers return at once), ``timeout`` s in all; whether they all did. A node destroyed right after
    its last publish takes what it had not yet delivered with it: a lockstep graph stopped at the end of a
    run left the recorder without the last 0.5 s of ticks (test_graph_tools, 1 run in 10)."""
    deadline = time.monotonic() + timeout
    acknowledged = True
    for publisher in list(node.publishers):
        remaining = max(0.0, deadline - time.monotonic())
        acknowledged = publisher.wait_for_all_acked(Duration(nanoseconds=int(remaining * 1e9))) and acknowledged
    return acknowledged


def spin_node(node_class, args=None, drain=False) -> None:
    """Run a node until Ctrl-C or SIGTERM, then clean up (the Jazzy idiom): ``spin_nodes`` with one node,
    built by ``node_class()``."""
    spin_nodes([node_class], args, drain)


def spin_nodes(factories, args=None, drain=False, on_error=None) -> int:
    """Build a node with each of ``factories`` (callables returning a node, in order) in one rclpy context,
    spin them on one executor until Ctrl-C or SIGTERM, then clean up; returns the exit status (0, or what
    ``on_error`` returned).

    Neither signal interrupts a callback: rclpy installs no handler, StopRequest counts the signal, and the
    executor is turned with a WAKE_PERIOD timeout so that an idle node sees the request promptly (rclpy's
    own SIGTERM handling sometimes left spin blocked in its wait set, seen with rclpy 7.1 on Jazzy). The
    context is still up after the stop, so with ``drain`` each node that has a ``drain(executor, aborted)``
    takes what is already queued in its subscriptions before the nodes are destroyed (the recorder: every
    message up to the stop ends in the file); ``aborted()`` turns true at a second signal.

    ``on_error(error)``: called with an exception a callback raised out of the executor (rclpy has logged it
    with the node's name); it returns the exit status, and the nodes stop as at a signal, their publishers
    not flushed (a node whose callback failed half-way may hold a half-written output). Without it the
    exception propagates, after the clean-up, as it does from rclpy.spin."""
    rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
    stop = StopRequest()
    stop.install()
    executor = make_executor()
    nodes = []
    status = 0
    try:
        for factory in factories:
            nodes.append(factory())
            executor.add_node(nodes[-1])
        try:
            while not stop.count and rclpy.ok():
                executor.spin_once(timeout_sec=WAKE_PERIOD)
        except ExternalShutdownException:
            raise
        except Exception as error:      # noqa: BLE001  (any callback's exception, whatever its type)
            if on_error is None:
                raise
            status = on_error(error)
        if status == 0 and drain and rclpy.ok():
            for node in nodes:
                if hasattr(node, 'drain'):
                    node.drain(executor, lambda: stop.count > 1)
        if status == 0 and rclpy.ok():
            for node in nodes:
                flush_publishers(node)
    except ExternalShutdownException:
        pass
    finally:
        executor.shutdown(timeout_sec=0)
        for node in reversed(nodes):
            node.destroy_node()
        rclpy.try_shutdown()
    return status
