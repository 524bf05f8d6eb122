"""Duration statistics of the nodes' /diagnostics (no rclpy): percentiles from log-spaced bins agree with the
samples' own within a bin (4.7 %), the maximum is exact, and a timed function records every call."""

import math

import numpy as np
import pytest

from aic_common.timing.durations import DeadlineClock, DurationHistogram, timed


def test_percentiles_match_the_samples_within_a_bin():
    rng = np.random.default_rng(3)
    samples = rng.lognormal(mean=math.log(2e-4), sigma=0.8, size=20_000)    # 0.2 ms typical, a long tail
    histogram = DurationHistogram()
    for value in samples:
        histogram.add(float(value))
    assert histogram.count == 20_000
    for q in (50, 90, 99, 99.9):
        exact = np.percentile(samples, q)
        assert exact <= histogram.percentile(q) <= exact * 10 ** (1 / 50) * 1.001, q   # the bin's upper edge
    assert histogram.max == pytest.approx(samples.max())
    assert histogram.percentile(100) == pytest.approx(samples.max())
    summary = histogram.summary_ms()
    assert summary['p50'] == pytest.approx(np.percentile(samples, 50) * 1e3, rel=0.05)


def test_out_of_range_durations_land_in_the_end_bins_and_reset_empties():
    histogram = DurationHistogram(low=1e-6, high=1.0)
    histogram.add(0.0)
    histogram.add(5.0)
    assert histogram.counts[0] == 1 and histogram.counts[-1] == 1
    assert histogram.percentile(100) == 5.0 == histogram.max
    histogram.reset()
    assert histogram.count == 0 and math.isnan(histogram.percentile(50))


def test_timed_records_every_call_and_keeps_the_function():
    first, second = DurationHistogram(), DurationHistogram()

    def update(x):
        """Doubles x."""
        if x < 0:
            raise ValueError('negative')
        return 2 * x

    wrapped = timed(update, first, second)
    assert wrapped(3) == 6 and wrapped.__doc__ == 'Doubles x.'
    with pytest.raises(ValueError):
        wrapped(-1)                                  # a failed update still took its time
    assert first.count == second.count == 2


def test_timed_reads_the_clock_it_is_given():
    """The nodes time their update step in CPU time (time.thread_time); a fake clock shows which is read."""
    readings = iter([10.0, 10.25])
    histogram = DurationHistogram()
    timed(lambda: None, histogram, clock=lambda: next(readings))()
    assert histogram.max == pytest.approx(0.25)


def test_the_share_since_a_snapshot_is_a_histogram_of_its_own():
    """How /diagnostics reports the last period without a second histogram on the tick path."""
    histogram = DurationHistogram()
    for value in (1e-4, 2e-4, 3e-4):
        histogram.add(value)
    then = histogram.counts.copy()
    for value in (5e-3, 6e-3):
        histogram.add(value)
    period = histogram.since(then)
    assert period.count == 2 and histogram.count == 5
    assert 5e-3 <= period.percentile(50) <= 5e-3 * 1.05
    assert math.isnan(histogram.since(histogram.counts.copy()).percentile(99))


def test_deadlines_do_not_drift_with_late_wake_ups():
    """A loop that wakes 0.3 ms late and works 0.9 ms each 2 ms tick: its deadlines stay on the 2 ms grid
    (a period-after-wake-up timer would fall 1.2 ms behind per tick), and nothing is skipped."""
    clock = DeadlineClock(2_000_000, start_ns=10_000_000)
    now = 10_000_000
    deadlines = []
    for _ in range(1000):
        deadline = clock.next(now)
        deadlines.append(deadline)
        now = max(now, deadline) + 300_000 + 900_000
    assert deadlines == [10_000_000 + 2_000_000 * k for k in range(1000)]
    assert clock.skipped == 0


def test_a_stalled_loop_skips_the_deadlines_it_missed_and_counts_them():
    clock = DeadlineClock(2_000_000, start_ns=0)
    assert clock.next(0) == 0
    assert clock.next(1_000_000) == 2_000_000
    # Stalled 7.5 ms after the tick due at 2 ms: the deadlines at 4, 6 and 8 ms have passed by a whole period
    # or more; the next one run is at 10 ms, the first not in the past.
    assert clock.next(9_500_000) == 10_000_000
    assert clock.skipped == 3
    # Late by less than a period: that deadline still runs (at once), nothing skipped.
    assert clock.next(11_000_000) == 12_000_000
    assert clock.next(13_900_000) == 14_000_000
    assert clock.next(17_000_000) == 16_000_000       # 1 ms late: run now
    assert clock.skipped == 3
    assert clock.next(20_000_000) == 20_000_000       # 18 ms passed by 2 ms = a period: skipped
    assert clock.skipped == 4
