"""The recorder's ledger of ticks (aic_tools.tick_ledger), with plain numbers: the expected counts are
worked out by hand from the stamps each test feeds it (ticks 2 ms apart, as the elbow's 500 Hz)."""

import pytest

from aic_tools.tick_ledger import TickLedger

PERIOD_NS = 2_000_000
STATES, ESTIMATES, COMMANDS = '/muscle_states', '/estimated_joint_states', '/muscle_commands'


def tick(k: int) -> int:
    """The stamp (ns) of tick k of a run that started at 10 s of sim time."""
    return 10_000_000_000 + k * PERIOD_NS


def ledger_with(received: dict) -> TickLedger:
    """A ledger fed, topic by topic, the ticks listed (in order)."""
    ledger = TickLedger(list(received))
    for topic, ticks in received.items():
        for k in ticks:
            ledger.receive(topic, tick(k))
    return ledger


def test_a_complete_recording_misses_nothing():
    ledger = ledger_with({STATES: range(100), ESTIMATES: range(100), COMMANDS: range(99)})
    assert ledger.missing() == {STATES: 0, ESTIMATES: 0, COMMANDS: 0}
    assert ledger.period_ns == PERIOD_NS
    assert ledger.topics[ESTIMATES].ticks == 100


def test_gaps_are_counted_per_topic():
    # Estimates of ticks 0-99 without 10-14 and 50: 6 missing. Commands without their first 3 (the ledger
    # counts from the sim's first tick, not from the topic's) and 70: 4 missing.
    estimates = [k for k in range(100) if not 10 <= k <= 14 and k != 50]
    commands = [k for k in range(3, 100) if k != 70]
    ledger = ledger_with({STATES: range(100), ESTIMATES: estimates, COMMANDS: commands})
    assert ledger.missing() == {STATES: 0, ESTIMATES: 6, COMMANDS: 4}


def test_a_resend_is_no_tick():
    # The lockstep sim re-publishes a tick it waits on; the nodes answer the repeated stamp again.
    ledger = TickLedger([STATES, ESTIMATES])
    answers = [ledger.receive(STATES, tick(k)) for k in (0, 1, 1, 1, 2)]
    assert answers == [True, True, False, False, True]
    assert ledger.receive(ESTIMATES, tick(0)) and not ledger.receive(ESTIMATES, tick(0))
    assert ledger.topics[STATES].ticks == 3
    # The period is the stamps' step, not spoilt by the repeats (a step of 0).
    assert ledger.period_ns == PERIOD_NS


def test_the_period_is_the_smallest_step_so_a_lost_state_does_not_stretch_it():
    ledger = ledger_with({STATES: [0, 1, 5, 6, 7], ESTIMATES: range(8)})
    assert ledger.period_ns == PERIOD_NS
    # The sim's own topic lacks ticks 2-4 (its period from the steps that are there).
    assert ledger.missing() == {STATES: 3, ESTIMATES: 0}


def test_progress_is_the_topic_furthest_behind():
    ledger = TickLedger([STATES, ESTIMATES, COMMANDS])
    assert ledger.progress_ns() is None
    for k in range(50):
        ledger.receive(STATES, tick(k))
    for k in range(40):
        ledger.receive(ESTIMATES, tick(k))
    # Commands not seen yet: a topic without a message does not hold the progress back (a node that does not
    # run in this graph, say the learner's), the others do.
    assert ledger.progress_ns() == tick(39)
    ledger.receive(COMMANDS, tick(20))
    assert ledger.progress_ns() == tick(20)


def test_nothing_is_counted_missing_before_the_period_is_known():
    ledger = ledger_with({STATES: [0], ESTIMATES: [0]})
    assert ledger.period_ns is None and ledger.missing() == {STATES: 0, ESTIMATES: 0}


def test_the_sims_topic_must_be_among_the_topics():
    with pytest.raises(ValueError, match='/muscle_states'):
        TickLedger([ESTIMATES, COMMANDS])
