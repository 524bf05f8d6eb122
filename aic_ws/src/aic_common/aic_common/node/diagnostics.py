"""/diagnostics (diagnostic_msgs/DiagnosticArray) of every node, the way ROS robot stacks report health:
one DiagnosticStatus per node, published every ``period`` s of wall time, with

- ``tick_rate_hz``: updates (ticks answered, messages written, requests served) per second of wall time
  over the last period, and ``ticks``, the total;
- ``rejected <topic>``: inputs refused per topic (the node's RejectCounter), and ``rejected_total``;
- ``safety <event>``: the node's safety events so far (watchdog trips, stale-input fallbacks, tension
  limiting, derating);
- ``compute_ms p50|p99|max``: CPU time of the node's update step per tick since start (ms; thread time:
  what the node computes, publishing included, not the time it waited for a core), and
  ``compute_ms p99 last period``; further duration statistics a node registers (the sim's command latency)
  the same way;
- ``update_cpu_s`` and ``callback_cpu_s``: CPU time (s, thread time) of every update step and of every
  per-tick input callback (decoding, checks, pairing, the update, publishing) since start; over a window,
  their differences divided by the ticks' give a node's cost per tick beyond its update step, the same
  whether the node runs alone or in a component container (the executor and the middleware are its
  process's, outside both);
- the node's own counters (informational).

Level: ERROR while the node reports a fault condition (for the sim: modules in safe hold after the command
watchdog fired), WARN when inputs were rejected or a safety event happened during the last period, else OK.
``diagnostic_status`` is plain message building (no rclpy); ``NodeDiagnostics`` is the publisher glue.
"""

import time

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

from aic_common.timing.durations import DurationHistogram, timed

DIAGNOSTICS_TOPIC = '/diagnostics'
DIAGNOSTICS_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=10, reliability=ReliabilityPolicy.RELIABLE,
                             durability=DurabilityPolicy.VOLATILE)
"""As diagnostic_updater publishes: reliable, keep-last 10, volatile."""


def diagnostic_status(name: str, hardware_id: str, tick_rate_hz: float, ticks: int, rejected: dict,
                      events: dict, counters: dict, new_events: int, fault: str = '',
                      durations: dict = None) -> DiagnosticStatus:
    """One node's status. ``rejected``: topic -> inputs refused so far; ``events``: safety event -> times
    so far; ``counters``: name -> number (informational); ``new_events``: rejects and safety events since
    the previous status (they make the level WARN); ``fault``: a standing fault (level ERROR, the message
    says what); ``durations``: name -> {'p50', 'p99', 'max', ...} in ms (duration statistics)."""
    status = DiagnosticStatus()
    status.name = name
    status.hardware_id = hardware_id
    total_rejected = sum(rejected.values())
    if fault:
        status.level, status.message = DiagnosticStatus.ERROR, fault
    elif new_events:
        status.level = DiagnosticStatus.WARN
        status.message = f'{new_events} rejected inputs or safety events in the last period'
    else:
        status.level, status.message = DiagnosticStatus.OK, 'ok'
    values = [('tick_rate_hz', f'{tick_rate_hz:.1f}'), ('ticks', str(ticks)),
              ('rejected_total', str(total_rejected))]
    values += [(f'rejected {topic}', str(count)) for topic, count in sorted(rejected.items())]
    values += [(f'safety {event}', str(count)) for event, count in events.items()]
    for duration, summary in (durations or {}).items():
        values += [(f'{duration}_ms {statistic}', f'{value:.4f}') for statistic, value in summary.items()]
    values += [(key, str(value)) for key, value in counters.items()]
    status.values = [KeyValue(key=k, value=v) for k, v in values]
    return status


class CpuTotal:
    """The sum (s) of the durations added to it: a DurationHistogram's ``add`` without the bins, for
    ``timed``."""

    def __init__(self):
        self.seconds = 0.0

    def add(self, seconds: float) -> None:
        self.seconds += seconds


class NodeDiagnostics:
    """Publishes the node's status every ``period`` s of wall time. The node wraps its update step with
    ``timed(update)`` (or calls ``tick()`` once per update when its cost is not of interest); ``events``
    and ``counters`` (callables returning name -> number) and ``fault`` (a callable returning '' or a
    description of a standing fault) are read at each publication."""

    def __init__(self, node, rejects=None, events=None, counters=None, fault=None, hardware_id: str = '',
                 period: float = 1.0):
        self._node = node
        self._rejects = rejects
        self._events = events or (lambda: {})
        self._counters = counters or (lambda: {})
        self._fault = fault or (lambda: '')
        self._hardware_id = hardware_id
        self._untimed_ticks = 0
        self._last_ticks = 0
        self._last_wall = time.monotonic()
        self._last_event_total = 0
        self.compute = DurationHistogram()
        """CPU time (s) of every update step since start (``timed``); its count is the timed ticks."""
        self._compute_counts_at_status = self.compute.counts.copy()
        self.update_cpu = CpuTotal()
        """CPU time (s) of every update step since start."""
        self.callback_cpu = CpuTotal()
        """CPU time (s) of every per-tick input callback since start (``timed_callback``)."""
        self._durations = {}
        self._publisher = node.create_publisher(DiagnosticArray, DIAGNOSTICS_TOPIC, DIAGNOSTICS_QOS)
        self._timer = node.create_timer(period, self.publish)

    @property
    def ticks(self) -> int:
        """Updates so far: the timed ones (``compute`` counts them) and those counted with ``tick()``."""
        return self._untimed_ticks + self.compute.count

    def tick(self) -> None:
        self._untimed_ticks += 1

    def timed(self, update):
        """``update`` wrapped to time each call, a tick each (compute_ms in the status)."""
        return timed(update, self.compute, self.update_cpu, clock=time.thread_time)

    def timed_callback(self, callback):
        """``callback`` (a per-tick input's) wrapped to add its CPU time to ``callback_cpu``."""
        return timed(callback, self.callback_cpu, clock=time.thread_time)

    def durations(self, name: str) -> DurationHistogram:
        """A histogram of durations (s) the node fills itself, reported as ``<name>_ms p50|p99|max``."""
        return self._durations.setdefault(name, DurationHistogram())

    def _duration_summaries(self) -> dict:
        summaries = {}
        if self.compute.count:
            # The last period's share from the counts then and now: the tick path fills one histogram only.
            period = self.compute.since(self._compute_counts_at_status)
            self._compute_counts_at_status = self.compute.counts.copy()
            summaries['compute'] = {**self.compute.summary_ms(), 'p99 last period': period.percentile(99) * 1e3}
        for name, histogram in self._durations.items():
            if histogram.count:
                summaries[name] = histogram.summary_ms()
        return summaries

    def status(self) -> DiagnosticStatus:
        now = time.monotonic()
        elapsed = max(now - self._last_wall, 1e-9)
        ticks = self.ticks
        rate = (ticks - self._last_ticks) / elapsed
        self._last_ticks, self._last_wall = ticks, now
        rejected = dict(self._rejects.counts) if self._rejects is not None else {}
        events = self._events()
        event_total = sum(rejected.values()) + sum(events.values())
        new_events, self._last_event_total = event_total - self._last_event_total, event_total
        counters = self._counters()
        if self.callback_cpu.seconds or self.update_cpu.seconds:
            counters = {**counters, 'update_cpu_s': f'{self.update_cpu.seconds:.6f}',
                        'callback_cpu_s': f'{self.callback_cpu.seconds:.6f}'}
        return diagnostic_status(self._node.get_fully_qualified_name(), self._hardware_id, rate, ticks,
                                 rejected, events, counters, new_events, self._fault(),
                                 self._duration_summaries())

    def publish(self) -> None:
        msg = DiagnosticArray()
        msg.header.stamp = self._node.get_clock().now().to_msg()
        msg.status = [self.status()]
        self._publisher.publish(msg)
