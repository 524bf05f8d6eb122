"""Which ticks a recorder holds, per per-tick topic. No rclpy.

Every per-tick message carries its tick's sim time as its first field (the header stamp, or /clock's time),
and the sim advances one control period per tick in either mode (a real-time deadline it skips is not
stepped, so the stamps stay one period apart). So a topic's ticks are its distinct stamps, and a tick the
recorder lacks shows as a gap between two of them. The ledger counts:

- ``ticks``: distinct stamps received (a lockstep re-send repeats its tick's stamp and is no tick);
- ``missing``: the ticks from the reference topic's first (the sim's first recorded state) up to the topic's
  newest that the topic has no message of. In lockstep every node answers every tick, so each one is a
  message lost on the way to the recorder. In real time it is a lost message or a tick the topic's node did
  not answer (a controller that fell behind: its own /diagnostics counts those);
- ``progress_ns``: the newest stamp up to which every topic seen so far has arrived (lockstep delivers each
  reliable writer's samples in order, so a topic at stamp s holds every tick before it unless one is
  missing). The sim holds its next tick while it is too far ahead of that (``RECORDER_WINDOW_TICKS``).
"""

REFERENCE_TOPIC = '/muscle_states'
"""The sim's per-tick state: its stamps are the ticks."""


class TopicTicks:
    """One topic's ticks: count, first and newest stamp (ns)."""

    __slots__ = ('ticks', 'first_ns', 'newest_ns')

    def __init__(self):
        self.ticks = 0
        self.first_ns = None
        self.newest_ns = None


class TickLedger:
    """The ticks of ``topics`` received so far (``receive``), and from them the period, the missing ticks
    per topic and the progress."""

    def __init__(self, topics, reference: str = REFERENCE_TOPIC):
        if reference not in topics:
            raise ValueError(f'the reference topic {reference} must be one of the topics {list(topics)}')
        self.reference = reference
        self.topics = {topic: TopicTicks() for topic in topics}
        self.period_ns = None
        """The sim's control period (ns): the smallest step between two of the reference's stamps seen."""

    def receive(self, topic: str, stamp_ns: int) -> bool:
        """Count a message of ``topic`` stamped ``stamp_ns``; True for a new tick, False for a re-send (the
        stamp of the topic's newest tick, or an older one)."""
        entry = self.topics[topic]
        if entry.newest_ns is not None and stamp_ns <= entry.newest_ns:
            return False
        if topic == self.reference and entry.newest_ns is not None:
            step = stamp_ns - entry.newest_ns
            self.period_ns = step if self.period_ns is None else min(self.period_ns, step)
        if entry.first_ns is None:
            entry.first_ns = stamp_ns
        entry.newest_ns = stamp_ns
        entry.ticks += 1
        return True

    def missing(self) -> dict:
        """Topic -> ticks without a message, from the sim's first recorded tick to the topic's newest (0 for
        every topic while the period is not yet known)."""
        start = self.topics[self.reference].first_ns
        result = {}
        for topic, entry in self.topics.items():
            if entry.newest_ns is None or self.period_ns is None or start is None:
                result[topic] = 0
                continue
            first = min(start, entry.first_ns)
            expected = round((entry.newest_ns - first) / self.period_ns) + 1
            result[topic] = max(0, expected - entry.ticks)
        return result

    def progress_ns(self):
        """The newest stamp every topic seen so far has reached (ns), or None before the first message."""
        seen = [entry.newest_ns for entry in self.topics.values() if entry.newest_ns is not None]
        return min(seen) if seen else None
