"""The analysis says which ticks a bag lacks (the cut at the experiment's end: aic_bags/test/test_reader.py)."""

from pathlib import Path

import numpy as np

from aic_analysis.metrics import missing_ticks
from aic_bags.reader import Bag, NamedSeries


def series(times, names=('a', 'b')):
    times = np.asarray(times, dtype=float)
    return NamedSeries(t=times, names=list(names), fields={'x': np.arange(2.0 * len(times)).reshape(-1, 2)})


def test_missing_ticks_are_counted_per_topic():
    ticks = [0.0, 0.002, 0.004, 0.006]
    bag = Bag(path=Path('run.mcap'), clock=np.array(ticks), series={
        '/muscle_states': series(ticks),
        '/estimated_joint_states': series([0.0, 0.006]),      # two ticks lost
        '/muscle_commands': series(ticks[:-1])})              # the last tick's answer still on its way
    assert missing_ticks(bag) == {'/estimated_joint_states': 2}


def test_a_tick_lost_on_every_topic_the_sims_own_state_included_is_counted():
    # Tick 2 lost everywhere (a recorder that stopped while the graph ran on): no topic holds it, so it is
    # found from the period, not from the states.
    ticks = [0.0, 0.002, 0.006, 0.008]
    bag = Bag(path=Path('run.mcap'), clock=np.array(ticks), series={
        '/muscle_states': series(ticks), '/estimated_joint_states': series(ticks)})
    assert missing_ticks(bag) == {'/muscle_states': 1, '/estimated_joint_states': 1, '/clock': 1}
