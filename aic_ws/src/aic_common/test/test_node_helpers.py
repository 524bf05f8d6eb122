"""RejectCounter: counts per topic, one throttled logger per topic, and admit() with a stamp order; scheduling;
parameter declaration."""

import json
import os
import subprocess
import sys
import threading
from types import SimpleNamespace

import pytest
import rclpy
from rclpy.exceptions import InvalidParameterTypeException, InvalidParameterValueException

from aic_common.checks.rejects import RejectCounter
from aic_common.checks.validation import StampOrder
from aic_common.node.declaration import declare
from aic_common.node.matching import parse_start_wait_for
from aic_common.timing import scheduling
from aic_common.timing.scheduling import apply_node_scheduling, apply_scheduling, parse_cpu_list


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


class RecordingLogger:
    def __init__(self):
        self.lines = []

    def info(self, text):
        self.lines.append(('info', text))

    def warning(self, text):
        self.lines.append(('warning', text))


def in_a_thread(function):
    """Run ``function`` in a thread of its own (scheduling applies to the calling thread: the test runner's
    own thread keeps its own) and return its result."""
    result = {}
    thread = threading.Thread(target=lambda: result.setdefault('value', function()))
    thread.start()
    thread.join()
    return result['value']


# A joined thread's task can outlive join() by a moment: a thread that is gone between the listing and the
# query is no thread of the process any more, and is left out.
THREAD_LISTING = """
from aic_common.timing.scheduling import process_threads

def living_threads(query):
    found = {}
    for tid in process_threads():
        try:
            found[tid] = query(tid)
        except ProcessLookupError:
            pass
    return found
"""


SCHEDULING_PROCESS = """
import json, os, threading
from aic_common.timing.scheduling import apply_scheduling
""" + THREAD_LISTING + """

class Logger:
    lines = []
    def info(self, text): self.lines.append(('info', text))
    def warning(self, text): self.lines.append(('warning', text))

# A thread started before, as the middleware's are when the node declares its parameters.
stop = threading.Event()
threading.Thread(target=stop.wait, daemon=True).start()
apply_scheduling(Logger(), 10, '0')
late = {}
thread = threading.Thread(target=lambda: late.update(policy=os.sched_getscheduler(0),
                                                     cpus=sorted(os.sched_getaffinity(0)),
                                                     tid=threading.get_native_id()))
thread.start(); thread.join()
# The late thread was not there when the call counted the threads.
threads = living_threads(lambda tid: (os.sched_getscheduler(tid), sorted(os.sched_getaffinity(tid))))
threads.pop(late['tid'], None)
print(json.dumps({'lines': Logger.lines, 'threads': list(threads.values()), 'late': late}))
"""


def test_scheduling_reaches_every_thread_of_the_process_or_is_refused_with_one_warning():
    """In a process of its own (the test runner's threads keep theirs): the thread started before the call
    and the one started after it get the affinity and, where the process may, SCHED_FIFO."""
    result = subprocess.run([sys.executable, '-c', SCHEDULING_PROCESS], capture_output=True, text=True,
                            timeout=60)
    assert result.returncode == 0, result.stderr
    report = json.loads(result.stdout)
    lines = [tuple(line) for line in report['lines']]
    threads = report['threads']
    assert len(threads) >= 2
    assert all(cpus == [0] for _, cpus in threads) and report['late']['cpus'] == [0]
    assert lines[0] == ('info', f'CPU affinity [0] for {len(threads)} threads')
    if lines[1][0] == 'info':
        assert lines[1] == ('info', f'SCHED_FIFO priority 10 for {len(threads)} threads')
        assert all(policy == os.SCHED_FIFO for policy, _ in threads)
        assert report['late']['policy'] == os.SCHED_FIFO
    else:            # without CAP_SYS_NICE: the node runs on, says why, and no thread is left real-time
        assert lines[1][0] == 'warning' and 'refused' in lines[1][1]
        assert all(policy == os.SCHED_OTHER for policy, _ in threads)


LEAVING_PROCESS = """
import json, os, threading
from aic_common.timing.scheduling import leave_realtime_scheduling
""" + THREAD_LISTING + """

# As the live viewer starts: a child of a SCHED_FIFO node, with a thread of its own (numpy's, say).
try:
    os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(10))
    inherited = True
except OSError:
    inherited = False
stop = threading.Event()
threading.Thread(target=stop.wait, daemon=True).start()
leave_realtime_scheduling()
late = {}
thread = threading.Thread(target=lambda: late.update(policy=os.sched_getscheduler(0)))
thread.start(); thread.join()
print(json.dumps({'inherited': inherited, 'late': late['policy'],
                  'threads': list(living_threads(os.sched_getscheduler).values())}))
"""


def test_a_helper_process_leaves_the_real_time_policy_it_inherited():
    """Every thread of the process, and a thread started afterwards, on the default scheduler."""
    result = subprocess.run([sys.executable, '-c', LEAVING_PROCESS], capture_output=True, text=True, timeout=60)
    assert result.returncode == 0, result.stderr
    report = json.loads(result.stdout)
    assert len(report['threads']) >= 2
    assert report['threads'] == [os.SCHED_OTHER] * len(report['threads'])
    assert report['late'] == os.SCHED_OTHER


def test_a_cpu_the_machine_lacks_is_refused_and_the_affinity_kept():
    def apply_and_read():
        logger = RecordingLogger()
        before = os.sched_getaffinity(0)
        apply_scheduling(logger, 0, '4096')
        return logger.lines, before, os.sched_getaffinity(0)
    lines, before, after = in_a_thread(apply_and_read)
    assert after == before
    assert len(lines) == 1 and lines[0][0] == 'warning' and "CPU affinity '4096' refused" in lines[0][1]


def test_the_nodes_of_one_process_must_ask_for_the_same_scheduling(monkeypatch):
    # As in a component container: the first node's request is the process's; the same CPUs written
    # otherwise are the same request, another priority is refused naming both nodes.
    monkeypatch.setattr(scheduling, '_process_scheduling', {})
    every_cpu = sorted(os.sched_getaffinity(0))
    as_range, as_list = f'{every_cpu[0]}-{every_cpu[-1]}', ','.join(map(str, every_cpu))

    def apply_twice_then_conflict():
        apply_node_scheduling('first', RecordingLogger(), 0, as_range)
        apply_node_scheduling('second', RecordingLogger(), 0, as_list)
        with pytest.raises(ValueError, match=r'node third asks for sched_priority 10 .* node first'):
            apply_node_scheduling('third', RecordingLogger(), 10, as_range)
    in_a_thread(apply_twice_then_conflict)


def test_cpu_lists():
    assert parse_cpu_list('') == set()
    assert parse_cpu_list('1') == {1}
    assert parse_cpu_list('0-2, 5') == {0, 1, 2, 5}


def declared(arguments, default, lower=None, upper=None):
    """The value ``declare`` gives a parameter 'rate' of a node started with ``arguments`` after --ros-args."""
    context = rclpy.Context()
    rclpy.init(args=['--ros-args', *arguments], context=context)
    try:
        node = rclpy.create_node('declare_test', context=context)
        try:
            return declare(node, 'rate', default, 'a rate (Hz)', lower, upper)
        finally:
            node.destroy_node()
    finally:
        rclpy.try_shutdown(context=context)


def test_an_integer_on_the_command_line_sets_a_double_parameter():
    # `-p control_rate:=500`, as a user types it: the number meant, as a float; the range still applies.
    value = declared(['-p', 'rate:=250'], 500.0, 1.0, 1000.0)
    assert value == 250.0 and isinstance(value, float)
    assert declared(['-p', 'rate:=250.5'], 500.0) == 250.5
    assert declared([], 500.0) == 500.0
    with pytest.raises(InvalidParameterValueException):
        declared(['-p', 'rate:=5000'], 500.0, 1.0, 1000.0)
    with pytest.raises(InvalidParameterTypeException):
        declared(['-p', 'rate:=fast'], 500.0)
    # An integer parameter keeps refusing a double (250.5 is no integer).
    with pytest.raises(InvalidParameterTypeException):
        declared(['-p', 'rate:=250.5'], 500)


def test_a_number_on_the_command_line_sets_a_string_parameter_to_the_text_typed():
    # `-p cpu_affinity:=1`: the command line reads a bare number as one, the parameter is the CPU list '1'.
    assert declared(['-p', 'rate:=1'], '') == '1'
    assert declared(['-p', 'rate:=0-1'], '') == '0-1'
    assert declared([], 'any') == 'any'


class _Info:
    def __init__(self, node_name):
        self.node_name = node_name


class _Subscription:
    def __init__(self, matched):
        self.matched = matched

    def get_publisher_count(self):
        return self.matched


class _Graph:
    """A node's graph view: publisher node names per topic."""

    def __init__(self, publishers):
        self.publishers = publishers

    def get_publishers_info_by_topic(self, topic):
        return [_Info(n) for n in self.publishers.get(topic, [])]

    def count_publishers(self, topic):
        return len(self.publishers.get(topic, []))


def test_unmatched_publishers_names_unseen_and_unmatched_writers_and_nothing_once_all_are_matched():
    from aic_common.node.matching import unmatched_publishers
    graph = _Graph({'/muscle_stiffness': ['aic', 'other'], '/target_posture': ['runner']})
    # A latched topic has a transient-local and a volatile subscription; the better matched one counts.
    subscriptions = {'/muscle_stiffness': [_Subscription(1)], '/target_posture': [_Subscription(0),
                                                                                   _Subscription(1)]}
    assert unmatched_publishers(graph, subscriptions, [('/muscle_stiffness', 'aic'), ('/muscle_stiffness', 'ekf'),
                                                       ('/clock', 'sim'), ('/target_posture', 'runner')]) == (
        '/muscle_stiffness: no ekf, /clock: not subscribed, /muscle_stiffness (1 of 2)')
    subscriptions['/muscle_stiffness'][0].matched = 2
    assert unmatched_publishers(graph, subscriptions, [('/muscle_stiffness', 'aic'),
                                                       ('/target_posture', 'runner')]) == ''
    assert unmatched_publishers(graph, subscriptions, []) == ''


def test_start_wait_for_names_a_subscriber_on_every_topic_or_on_one():
    every = ('/muscle_states', '/clock')
    assert parse_start_wait_for('', every) == []
    assert parse_start_wait_for('mcap_recorder, muscle_model_learner@/vision/joint_states', every) == [
        ('mcap_recorder', ('/muscle_states', '/clock')), ('muscle_model_learner', ('/vision/joint_states',))]
    for bad in ('learner@', 'learner@vision', '@/clock'):
        with pytest.raises(ValueError, match=bad):
            parse_start_wait_for(bad, every)
