"""RejectCounter: counts per topic, one throttled logger per topic, and admit() with a stamp order."""

from types import SimpleNamespace

from aic_common.node_utils import RejectCounter
from aic_common.validation import StampOrder


class FakeLogger:
    def __init__(self, name, log):
        self.name = name
        self.log = log

    def get_child(self, name):
        return FakeLogger(f'{self.name}.{name}', self.log)

    def error(self, message, throttle_duration_sec=None):
        self.log.append((self.name, message, throttle_duration_sec))


class FakeNode:
    def __init__(self):
        self.log = []

    def get_logger(self):
        return FakeLogger('node', self.log)


def stamp(sec, nanosec=0):
    return SimpleNamespace(sec=sec, nanosec=nanosec)


def test_each_topic_is_counted_and_logged_on_its_own_throttled_logger():
    node = FakeNode()
    rejects = RejectCounter(node, period=2.0)
    rejects.reject('/muscle_states', 'tension of a = -1 N outside [0, 539.3] N')
    rejects.reject('/muscle_states', 'length has 2 entries for 3 names')
    rejects.reject('/geometric_model/get_muscle_targets', 'unknown joint names: [x]')
    assert rejects.counts == {'/muscle_states': 2, '/geometric_model/get_muscle_targets': 1}
    assert rejects.total() == 3
    assert rejects.last_reason['/muscle_states'] == 'length has 2 entries for 3 names'
    assert [(name, period) for name, _, period in node.log] == [
        ('node.rejected.muscle_states', 2.0), ('node.rejected.muscle_states', 2.0),
        ('node.rejected.geometric_model.get_muscle_targets', 2.0)]
    assert node.log[1][1] == 'rejected /muscle_states: length has 2 entries for 3 names (2 rejected so far)'
    # One logger object per topic, kept: rclpy's throttle state lives in the logger object.
    assert len(rejects._loggers) == 2


def test_admit_checks_content_then_stamp_order_and_records_accepted_stamps():
    rejects = RejectCounter(FakeNode())
    order = StampOrder()
    assert rejects.admit('/t', None, order, stamp(5)) is True
    assert order.newest_ns == 5_000_000_000
    assert rejects.admit('/t', None, order, stamp(5)) is True             # a lockstep re-send
    assert rejects.admit('/t', None, order, stamp(4, 999_000_000)) is False
    assert rejects.last_reason['/t'].startswith('out-of-order stamp 4999000000 ns')
    assert rejects.admit('/t', 'current has non-finite values', order, stamp(6)) is False
    assert order.newest_ns == 5_000_000_000                                # a refused message moves nothing
    assert rejects.admit('/t', None) is True and rejects.admit('/t', 'bad') is False
    assert rejects.counts == {'/t': 3}
