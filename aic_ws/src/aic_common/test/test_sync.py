from aic_common.checks.validation import check_arrays, check_names, check_range
from aic_common.stamps import ns_to_stamp, stamp_to_ns
from aic_common.wire.sync import StampPairing, TickGate


class Stamp:
    sec = 0
    nanosec = 0


def test_stamp_round_trip():
    s = Stamp()
    ns_to_stamp(12_345_678_901, s)
    assert (s.sec, s.nanosec) == (12, 345_678_901)
    assert stamp_to_ns(s) == 12_345_678_901


def test_lockstep_pairs_by_equal_stamp_in_either_arrival_order():
    pairing = StampPairing(exact=True)
    assert pairing.push_primary(2, 'p2') == []          # its state has not arrived yet
    assert pairing.push_secondary(1, 's1') == []
    assert pairing.push_secondary(2, 's2') == [(2, 'p2', 's2')]
    assert pairing.push_primary(1, 'p1') == [(1, 'p1', 's1')]


def test_realtime_pairs_with_the_newest_secondary():
    pairing = StampPairing(exact=False)
    assert pairing.push_primary(5, 'p5') == []          # nothing to pair with yet
    pairing.push_secondary(3, 's3')
    pairing.push_secondary(4, 's4')
    assert pairing.push_primary(6, 'p6') == [(6, 'p6', 's4')]


def test_pipelined_lockstep_pairs_each_tick_with_the_previous_ticks_secondary():
    """Tick k is answered with the secondary of tick k-1 whichever arrives first; the first tick with its
    own (so that the sim's re-sends of tick 0 cover discovery); a re-sent tick asks for the same again."""
    pairing = StampPairing(exact=True, previous_tick=True)
    assert pairing.push_primary(0, 'p0') == []                      # tick 0 waits for its own secondary
    assert pairing.push_primary(0, 'p0') == []                      # the sim re-sends tick 0
    assert pairing.push_secondary(0, 's0') == [(0, 'p0', 's0')]
    assert pairing.push_primary(0, 'p0') == [(0, 'p0', 's0')]
    assert pairing.push_primary(2, 'p2') == [(2, 'p2', 's0')]       # tick 0's secondary already there
    assert pairing.push_primary(4, 'p4') == []                      # tick 2's still in flight
    assert pairing.push_secondary(4, 's4') == []                    # tick 4's own: not what tick 4 uses
    assert pairing.push_secondary(2, 's2') == [(4, 'p4', 's2')]
    assert pairing.push_primary(4, 'p4') == [(4, 'p4', 's2')]


def test_pairing_history_is_bounded():
    pairing = StampPairing(exact=True, history=4)
    for k in range(10):
        pairing.push_secondary(k, k)
    assert pairing.push_primary(2, 'old') == []
    assert pairing.push_primary(9, 'new') == [(9, 'new', 9)]


def test_tick_gate():
    gate = TickGate()
    assert gate.check(10) == 'new'
    gate.done(10, 'out10')
    assert gate.check(10) == 'repeat' and gate.cached_output == 'out10'
    assert gate.check(9) == 'old'
    assert gate.check(11) == 'new'


def test_validation_messages():
    assert check_names(['a', 'b'], ['a', 'b']) is None
    assert 'duplicate' in check_names(['a', 'a'])
    assert 'unknown' in check_names(['a', 'x'], ['a', 'b'])
    assert 'order' in check_names(['b', 'a'], ['a', 'b'])
    assert check_names(['b'], ['a', 'b'], allow_subset=True) is None
    assert check_arrays(2, length=[1.0, 2.0]) is None
    assert 'entries' in check_arrays(2, length=[1.0])
    assert 'non-finite' in check_arrays(2, length=[1.0, float('nan')])
    assert check_range(['j'], [0.5], [0.0], [1.0]) is None
    assert 'outside' in check_range(['j'], [1.5], [0.0], [1.0])
    assert 'outside' in check_range(['j'], [float('nan')], [0.0], [1.0])


def test_tick_gate_admit_republishes_the_cached_output_for_a_repeat():
    gate = TickGate()
    sent = []
    assert gate.admit(5, sent.append) is True
    gate.done(5, 'out5')
    assert gate.admit(5, sent.append) is False and sent == ['out5']
    assert gate.admit(4, sent.append) is False and sent == ['out5']   # older: dropped, nothing sent
    assert gate.admit(6, sent.append) is True


class FakeStates:
    name = ['a', 'b']
    length = [0.1, 0.2]
    velocity = [0.0, 0.0]
    tension = [20.0, 20.0]
    temperature = [25.0, 25.0]
    current = [0.2, 0.2]


def test_muscle_state_check_covers_every_array():
    from aic_common.checks.validation import check_joint_states, check_muscle_states
    assert check_muscle_states(FakeStates(), ['a', 'b']) is None
    bad = FakeStates()
    bad.temperature = [25.0, float('inf')]
    assert 'temperature has non-finite' in check_muscle_states(bad, ['a', 'b'])
    assert 'differs' in check_muscle_states(FakeStates(), ['a', 'c'])

    class Joints:
        name = ['j']
        position = [0.1]
        velocity = []
    assert check_joint_states(Joints(), ['j']) is None
    assert 'velocity has 0 entries' in check_joint_states(Joints(), ['j'], fields=('position', 'velocity'))


def test_named_message_check_refuses_negative_values_where_asked():
    from aic_common.checks.validation import check_named_message

    class Tensions:
        name = ['a', 'b']
        tension = [20.0, -1.0]
    assert check_named_message(Tensions(), ['a', 'b'], ('tension',)) is None
    assert check_named_message(Tensions(), ['a', 'b'], ('tension',), nonnegative=('tension',)) == \
        'negative tension'
