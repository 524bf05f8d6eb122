"""Thin rclpy helpers shared by the nodes: parameter declaration with descriptors and ranges, throttled
rejection logging, and the Jazzy spin/shutdown idiom."""

import dataclasses
import os
import signal
import time

import rclpy
from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor
from rclpy.duration import Duration
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.parameter import Parameter
from rclpy.signals import SignalHandlerOptions

from .constants import LOCKSTEP_DEFAULT
from .parameters import ParameterSpec, declare_parameters

EXECUTOR_VARIABLE = 'AIC_EXECUTOR'
"""Environment variable choosing every node's executor: ``events`` (rclpy.experimental.EventsExecutor, in
C++: no wait set rebuilt in Python per callback) or ``single`` (rclpy's SingleThreadedExecutor)."""
DEFAULT_EXECUTOR = 'events'
"""Measured 2026-12-15 (docs/notebook.md, Performance): with every process on it the bare relay chain at 116 muscles
runs 681 instead of 462 ticks/s, the elbow graph 456 instead of 242 in lockstep and misses 32 instead of 86 %
of its ticks at 500 Hz; the test suite passes on either. ``AIC_EXECUTOR=single`` goes back to rclpy's
default executor (the EventsExecutor is still in rclpy.experimental on Jazzy)."""

WAKE_PERIOD = 0.1
"""Wall time (s) an idle node waits at most before it looks at a stop request (Ctrl-C, SIGTERM)."""


def _integer_override_as_double(node, name: str) -> None:
    """``-p control_rate:=500`` reaches rclpy as an integer, and rclpy refuses an integer for a double
    parameter at declaration (InvalidParameterTypeException); the same number is meant, so the override
    becomes the double before the declaration. rclpy keeps the overrides in ``Node._parameter_overrides``
    (the one place it reads them from when declaring)."""
    overrides = getattr(node, '_parameter_overrides', {})
    override = overrides.get(name)
    if override is not None and override.type_ == Parameter.Type.INTEGER:
        overrides[name] = Parameter(name, Parameter.Type.DOUBLE, float(override.value))


def _number_override_as_string(node, name: str) -> None:
    """``-p cpu_affinity:=1`` reaches rclpy as an integer (the command line's YAML reads a bare number so),
    and rclpy refuses it for a string parameter; the text typed is meant, so the override becomes that
    string before the declaration."""
    overrides = getattr(node, '_parameter_overrides', {})
    override = overrides.get(name)
    if override is not None and override.type_ in (Parameter.Type.INTEGER, Parameter.Type.DOUBLE):
        overrides[name] = Parameter(name, Parameter.Type.STRING, str(override.value))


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
    if isinstance(default, float):
        _integer_override_as_double(node, name)
    elif isinstance(default, str):
        _number_override_as_string(node, name)
    value = node.declare_parameter(name, default, descriptor).value
    if choices is not None and value not in choices:
        raise ValueError(f'parameter {name}={value!r} must be one of {choices}')
    return value


LOCKSTEP = ParameterSpec('lockstep', LOCKSTEP_DEFAULT, 'true: lockstep run ({effect}); false: real time.',
                         read_only=True)
"""The ``lockstep`` parameter every node has, with the one default (aic_common.constants.LOCKSTEP_DEFAULT),
read-only. ``{effect}`` in its description is what it changes in the node (``lockstep_parameter``)."""


def lockstep_parameter(effect: str) -> ParameterSpec:
    """``LOCKSTEP`` for a node in which lockstep does ``effect``."""
    return dataclasses.replace(LOCKSTEP, description=LOCKSTEP.description.format(effect=effect))


def declare_lockstep(node, what: str) -> bool:
    """Declare the ``lockstep`` parameter every node has (``LOCKSTEP``); ``what`` says what it changes in
    this node."""
    return declare_parameters(node, (lockstep_parameter(what),)).lockstep


def parse_cpu_list(text: str) -> set:
    """CPU numbers from '0,2' or '0-3' or '' (every CPU: empty set)."""
    cpus = set()
    for part in filter(None, (p.strip() for p in text.split(','))):
        first, _, last = part.partition('-')
        cpus.update(range(int(first), int(last or first) + 1))
    return cpus


def process_threads() -> list:
    """Thread ids of this process (Linux: /proc/self/task), the middleware's threads among them."""
    return sorted(int(tid) for tid in os.listdir('/proc/self/task'))


def _stat_fields(pid: int):
    """The fields of /proc/``pid``/stat after the command name (state first), or None once it has gone."""
    try:
        with open(f'/proc/{pid}/stat') as stat:
            return stat.read().rsplit(')', 1)[1].split()
    except (FileNotFoundError, ProcessLookupError, IndexError):
        return None


def alive(pid: int) -> bool:
    """Whether process ``pid`` runs (a zombie has exited; Linux /proc)."""
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    fields = _stat_fields(pid)
    return fields is not None and fields[0] != 'Z'


def process_cpu_seconds(pid: int):
    """CPU time (s, user + system, every thread) process ``pid`` has used so far, from /proc; None once it has
    gone."""
    fields = _stat_fields(pid)
    # Fields after the name: state, ppid, ..., utime and stime are the 12th and 13th.
    return None if fields is None else (int(fields[11]) + int(fields[12])) / os.sysconf('SC_CLK_TCK')


def apply_scheduling(logger, priority: int, cpus: str) -> None:
    """Give every thread of the process (the executor's, the sim's tick loop, the middleware's receive and
    event threads: a sample waits for the slowest of them) the SCHED_FIFO ``priority`` (0: leave the
    default time-sharing scheduler) and the CPU affinity ``cpus`` ('' = any); threads started later inherit
    both from the thread that starts them. Linux sets both per thread, so each is set by its id. Where the
    process may not (no CAP_SYS_NICE, no rtprio limit, a CPU it does not have), the node says so in one
    warning and runs on as it is: a robot's controller must not refuse to start over a priority."""
    threads = process_threads()
    if cpus:
        try:
            wanted = parse_cpu_list(cpus)
            for tid in threads:
                os.sched_setaffinity(tid, wanted)
            logger.info(f'CPU affinity {sorted(os.sched_getaffinity(0))} for {len(threads)} threads')
        except (OSError, ValueError) as error:
            logger.warning(f'CPU affinity {cpus!r} refused ({error}); running on CPUs '
                           f'{sorted(os.sched_getaffinity(0))}')
    if priority:
        try:
            for tid in threads:
                os.sched_setscheduler(tid, os.SCHED_FIFO, os.sched_param(priority))
            logger.info(f'SCHED_FIFO priority {priority} for {len(threads)} threads')
        except OSError as error:
            for tid in threads:     # all or none: a half real-time process only inverts priorities
                try:
                    os.sched_setscheduler(tid, os.SCHED_OTHER, os.sched_param(0))
                except OSError:
                    pass
            logger.warning(f'SCHED_FIFO priority {priority} refused ({error}): running on the default '
                           'scheduler; the process needs CAP_SYS_NICE or an rtprio limit (ulimit -r)')


_process_scheduling = {}
"""The scheduling the first node of this process asked for: {'priority', 'cpus', 'node'} (empty before)."""


def _cpu_set(cpus: str):
    """The CPUs of a ``cpu_affinity`` text ('0,1' and '0-1' are the same), or the text if it is none."""
    try:
        return frozenset(parse_cpu_list(cpus))
    except ValueError:
        return cpus


def apply_node_scheduling(node_name: str, logger, priority: int, cpus: str) -> None:
    """``apply_scheduling`` for a node's ``sched_priority`` and ``cpu_affinity``. Linux schedules threads, not
    nodes: both apply to the whole process, so every node of a process (a component container's) must ask
    for the same. The first node sets them; a later node that asks for the same applies them again (threads
    started since get them too), one that asks for other values is refused with ValueError naming both
    nodes: silently the last would win and, say, put a node meant to be real-time on the default
    scheduler."""
    if _process_scheduling and (_process_scheduling['priority'], _cpu_set(_process_scheduling['cpus'])) != (
            priority, _cpu_set(cpus)):
        raise ValueError(
            f"node {node_name} asks for sched_priority {priority} and cpu_affinity {cpus!r}, but node "
            f"{_process_scheduling['node']} of the same process asked for {_process_scheduling['priority']} and "
            f"{_process_scheduling['cpus']!r}: both apply to the whole process (every node of a container), so "
            'give every node of the process the same')
    _process_scheduling.update(priority=priority, cpus=cpus, node=_process_scheduling.get('node', node_name))
    apply_scheduling(logger, priority, cpus)


def leave_realtime_scheduling(policy: int = os.SCHED_OTHER) -> None:
    """Put every thread of this process on ``policy``: the default time-sharing scheduler, at priority 0 (a
    process may always lower its own), or SCHED_IDLE (only the CPU time no other thread wants). A process a
    SCHED_FIFO node starts inherits the node's policy; a helper off the tick path (the live viewer, drawing
    in software) would then take the CPU from the graph at the graph's own priority, whatever its niceness.
    Threads started later inherit the caller's policy; those a library started at import (OpenBLAS's) are
    set one by one."""
    for tid in process_threads():
        try:
            os.sched_setscheduler(tid, policy, os.sched_param(0))
        except OSError:     # a thread that has just exited
            pass


class RejectCounter:
    """Counts refused inputs per topic (``counts``), keeps the latest reason (``last_reason``) and logs an
    error at most once per ``period`` seconds per topic, with the count so far (so the log shows how many
    were dropped in between).

    rclpy throttles per logger and call site, and every topic is logged from the one line here: each topic
    gets its own child logger (``<node>.rejected.<topic>``), created once, so that a flood of bad messages on
    one topic does not hide the first bad message on another."""

    def __init__(self, node, period: float = 2.0):
        self._node = node
        self._period = period
        self._loggers = {}
        self.counts = {}
        self.last_reason = {}

    def reject(self, topic: str, reason: str) -> None:
        self.counts[topic] = self.counts.get(topic, 0) + 1
        self.last_reason[topic] = reason
        logger = self._loggers.get(topic)
        if logger is None:
            child = 'rejected.' + ('.'.join(part for part in topic.split('/') if part) or 'input')
            logger = self._loggers[topic] = self._node.get_logger().get_child(child)
        logger.error(f'rejected {topic}: {reason} ({self.counts[topic]} rejected so far)',
                     throttle_duration_sec=self._period)

    def admit(self, topic: str, error, order=None, stamp=None) -> bool:
        """Whether an input may be used: ``error`` (the result of its content check) is None and, with
        ``order`` (an ``aic_common.validation.StampOrder`` of the topic), ``stamp`` is in order; the stamp is
        then recorded as accepted. Otherwise the input is rejected (counted, logged) and False returned."""
        if error is None and order is not None:
            error = order.check(stamp)
        if error is not None:
            self.reject(topic, error)
            return False
        if order is not None:
            order.accept(stamp)
        return True

    def total(self) -> int:
        """Inputs refused on every topic together."""
        return sum(self.counts.values())


def parse_start_wait_for(text: str, every_topic) -> list:
    """``start_wait_for`` ('mcap_recorder,muscle_model_learner@/vision/joint_states'), as the
    ``required`` of ``unmatched_subscriptions``: a bare node name must be subscribed to each topic of
    ``every_topic``, 'node@/topic' to that topic."""
    required = []
    for entry in filter(None, (item.strip() for item in text.split(','))):
        name, at, topic = entry.partition('@')
        if not name or (at and not topic.startswith('/')):
            raise ValueError(f"start_wait_for entry {entry!r} is neither 'node' nor 'node@/topic'")
        required.append((name, (topic,) if at else tuple(every_topic)))
    return required


def unmatched_subscriptions(node, publishers, required=()) -> str:
    """What keeps ``publishers`` from reaching their subscribers: topics with fewer matched readers than
    ``node``'s graph shows subscriptions ('topic (matched of known)'), and for each (name, topics) of
    ``required`` the topics on which ``node`` does not yet see that node subscribed ('topic: no <name>');
    '' when nothing. A node that starts a run on request checks this first: a subscriber not yet
    discovered, or discovered but not yet matched, would miss the first messages. The graph
    (ros_discovery_info) and the matching (DDS discovery) arrive separately, and a subscriber this node's
    graph does not show yet counts for neither side: a subscriber that must not miss a message is named in
    ``required``."""
    gaps = []
    published = {publisher.topic_name for publisher in publishers}
    for name, topics in required:
        for topic in topics:
            if topic not in published:
                gaps.append(f'{topic}: not published by {node.get_name()} (required for {name})')
            elif name not in {info.node_name for info in node.get_subscriptions_info_by_topic(topic)}:
                gaps.append(f'{topic}: no {name}')
    for publisher in publishers:
        known = node.count_subscribers(publisher.topic_name)
        matched = publisher.get_subscription_count()
        if matched < known:
            gaps.append(f'{publisher.topic_name} ({matched} of {known})')
    return ', '.join(gaps)


def unmatched_publishers(node, subscriptions_by_topic, expected) -> str:
    """The reader's side of ``unmatched_subscriptions``: for each (topic, publisher node) of ``expected``,
    'topic: no <node>' while ``node``'s graph does not show that publisher, and 'topic (matched of known)'
    while the best-matched of ``node``'s subscriptions on the topic has matched fewer publishers than the
    graph shows; '' when nothing. A recorder answers this before a run starts: a writer it has not matched
    sends it nothing, and a writer not yet in its graph counts for neither side."""
    gaps = []
    for topic, name in expected:
        if topic not in subscriptions_by_topic:
            gaps.append(f'{topic}: not subscribed')
        elif name not in {info.node_name for info in node.get_publishers_info_by_topic(topic)}:
            gaps.append(f'{topic}: no {name}')
    for topic in dict.fromkeys(t for t, _ in expected if t in subscriptions_by_topic):
        known = node.count_publishers(topic)
        matched = max(s.get_publisher_count() for s in subscriptions_by_topic[topic])
        if matched < known:
            gaps.append(f'{topic} ({matched} of {known})')
    return ', '.join(gaps)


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
