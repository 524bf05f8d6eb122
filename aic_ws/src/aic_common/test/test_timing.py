"""Duration statistics of the nodes' /diagnostics (no rclpy): percentiles from log-spaced bins agree with the
samples' own within a bin (4.7 %), the maximum is exact, and a timed function records every call."""

import math

import numpy as np
import pytest

from aic_common.timing import DurationHistogram, timed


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
