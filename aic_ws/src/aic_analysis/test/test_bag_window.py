"""The analysis looks at a run up to the experiment's end only, and says which ticks a bag lacks."""

from pathlib import Path

import numpy as np

from aic_analysis.analysis import missing_ticks
from aic_analysis.bag import Bag, NamedSeries


def series(times, names=('a', 'b')):
    times = np.asarray(times, dtype=float)
    return NamedSeries(t=times, names=list(names), fields={'x': np.arange(2.0 * len(times)).reshape(-1, 2)})


def test_a_bag_cut_at_the_end_keeps_that_tick_and_nothing_after():
    bag = Bag(path=Path('run.mcap'), series={'/muscle_states': series([0.0, 0.002, 0.004, 0.006])},
              clock=np.array([0.0, 0.002, 0.004, 0.006]))
    cut = bag.until(0.004)
    assert cut['/muscle_states'].t.tolist() == [0.0, 0.002, 0.004]
    assert cut['/muscle_states'].fields['x'].tolist() == [[0.0, 1.0], [2.0, 3.0], [4.0, 5.0]]
    assert cut.end_time == 0.004 and bag.end_time == 0.006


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
