"""Duration statistics that a node can keep at its tick rate for hours: log-spaced histogram bins instead of
the samples (a node at 500 Hz for 10 minutes makes 300 000), so percentiles cost O(bins) at any time and
recording costs one index computation. No rclpy."""

import functools
import math
import time

import numpy as np


class DurationHistogram:
    """Durations (s) counted in log-spaced bins from ``low`` to ``high`` s, ``bins_per_decade`` per decade
    (50: each bin is 4.7 % wide, the resolution of every percentile). Durations outside the range count in
    the first or last bin; ``max`` is kept exactly."""

    def __init__(self, low: float = 1e-6, high: float = 10.0, bins_per_decade: int = 50):
        if not 0.0 < low < high:
            raise ValueError('need 0 < low < high')
        self.low = low
        self.bins_per_decade = bins_per_decade
        self.edges = low * 10.0 ** (np.arange(int(math.ceil(math.log10(high / low) * bins_per_decade)) + 1)
                                    / bins_per_decade)
        """Bin edges (s); bin i holds durations in [edges[i], edges[i + 1])."""
        self.counts = np.zeros(len(self.edges) - 1, dtype=np.int64)
        self.max = 0.0
        """Longest duration recorded (s)."""

    @property
    def count(self) -> int:
        return int(self.counts.sum())

    def add(self, seconds: float) -> None:
        index = int(math.log10(seconds / self.low) * self.bins_per_decade) if seconds > self.low else 0
        self.counts[min(index, len(self.counts) - 1)] += 1
        self.max = max(self.max, seconds)

    def percentile(self, q: float) -> float:
        """The q-th percentile (s, 0 < q <= 100): the upper edge of the bin in which it falls, never above
        ``max``; NaN when nothing was recorded."""
        total = self.count
        if total == 0:
            return float('nan')
        index = min(int(np.searchsorted(np.cumsum(self.counts), q / 100.0 * total)), len(self.counts) - 1)
        if index == len(self.counts) - 1:
            return self.max          # the last bin also holds everything above ``high``
        return min(float(self.edges[index + 1]), self.max)

    def summary_ms(self) -> dict:
        """{'p50', 'p99', 'max'} in ms."""
        return {'p50': self.percentile(50) * 1e3, 'p99': self.percentile(99) * 1e3, 'max': self.max * 1e3}

    def since(self, earlier_counts: np.ndarray) -> 'DurationHistogram':
        """The durations added since ``earlier_counts`` (a copy of ``counts`` taken then), as a histogram of
        their own; its ``max`` is this one's (an upper bound: the longest of them is not kept)."""
        part = DurationHistogram.__new__(DurationHistogram)
        part.low, part.bins_per_decade, part.edges = self.low, self.bins_per_decade, self.edges
        part.counts = self.counts - earlier_counts
        part.max = self.max
        return part

    def reset(self) -> None:
        self.counts[:] = 0
        self.max = 0.0


def timed(function, *histograms: DurationHistogram, clock=time.perf_counter):
    """``function`` wrapped so that the duration (s, by ``clock``: wall time by default, ``time.thread_time``
    for the CPU time of the calling thread) of every call is added to each histogram."""
    @functools.wraps(function)
    def wrapper(*args, **kwargs):
        start = clock()
        try:
            return function(*args, **kwargs)
        finally:
            elapsed = clock() - start
            for histogram in histograms:
                histogram.add(elapsed)
    return wrapper


class DeadlineClock:
    """Absolute deadlines of a periodic loop: tick k is due at ``start_ns + k period_ns`` (monotonic clock,
    ns). Sleeping until each deadline, never for a period after the previous wake-up, keeps the rate exact:
    the wake-up's lateness and the step's own time do not add up from tick to tick.

    ``next(now_ns)`` returns the next deadline. When the loop is so late that the next deadline has already
    passed by a whole period, the passed deadlines are not run late one after the other (each would step a
    robot that is already behind): the clock moves on to the first deadline at or after ``now_ns`` and
    counts the passed ones in ``skipped``."""

    def __init__(self, period_ns: int, start_ns: int):
        if period_ns <= 0:
            raise ValueError('period_ns must be positive')
        self.period_ns = int(period_ns)
        self.start_ns = int(start_ns)
        self.tick = 0
        """The index of the deadline ``next`` returned last (0: ``start_ns``, not yet returned)."""
        self.skipped = 0
        """Deadlines passed without being returned: ticks the loop did not run."""
        self._started = False

    def deadline(self, tick: int) -> int:
        return self.start_ns + tick * self.period_ns

    def next(self, now_ns: int) -> int:
        """The deadline (ns) to sleep until before the next tick."""
        if not self._started:
            self._started = True
        else:
            self.tick += 1
        if now_ns - self.deadline(self.tick) >= self.period_ns:
            caught_up = -(-(now_ns - self.start_ns) // self.period_ns)     # ceil: the first not in the past
            self.skipped += caught_up - self.tick
            self.tick = caught_up
        return self.deadline(self.tick)
