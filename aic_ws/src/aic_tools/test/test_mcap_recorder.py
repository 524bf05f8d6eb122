"""Recorder roundtrip: run mcap_recorder as a subprocess, publish custom and standard messages, stop it
with SIGINT or SIGTERM, read the file back with mcap_ros2 (decoder from the stored schema)."""

import contextlib
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import rclpy
from mcap.reader import make_reader
from mcap_ros2.reader import read_ros2_messages
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState

from aic_common.node.qos import CONTROL_QOS, CommandPublisher
from aic_common.testing import ros_node
from aic_interfaces.msg import MuscleStiffness

PACKAGE_DIR = Path(__file__).resolve().parents[1]


def _start_recorder(output: Path, topics, *parameters):
    env = dict(os.environ)
    env['PYTHONPATH'] = f'{PACKAGE_DIR}:{env.get("PYTHONPATH", "")}'
    # lockstep: reliable subscriptions, so that every message published here must be in the bag.
    command = [sys.executable, '-m', 'aic_tools.mcap_recorder_node', '--ros-args', '-p', f'output:={output}',
               '-p', 'lockstep:=true',
               '-p', 'topics:=[' + ','.join(f'"{t}"' for t in topics) + ']']
    for parameter in parameters:
        command += ['-p', parameter]
    return subprocess.Popen(command, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)


@contextlib.contextmanager
def _recorder(output: Path, topics, *parameters):
    """The recorder subprocess; killed if the test left it running."""
    recorder = _start_recorder(output, topics, *parameters)
    try:
        yield recorder
    finally:
        if recorder.poll() is None:
            recorder.kill()
            recorder.wait()


def _wait_matched(node, publishers, recorder, timeout=30.0):
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if all(p.get_subscription_count() > 0 for p in publishers):
            return
        if recorder.poll() is not None:
            raise AssertionError('recorder died: ' + recorder.stdout.read())
        rclpy.spin_once(node, timeout_sec=0.05)
    raise AssertionError('recorder never subscribed')


@pytest.mark.parametrize('stop_signal', [signal.SIGINT, signal.SIGTERM])
def test_roundtrip(tmp_path, stop_signal):
    output = tmp_path / 'bag.mcap'
    topics = ['/muscle_stiffness', '/ground_truth/joint_states', '/target_posture', '/clock']
    with ros_node('recorder_test_publisher') as node:
        # A latched target published before the recorder exists must still be recorded.
        target_pub = CommandPublisher(node, JointState, '/target_posture')
        target = JointState(name=['elbow_pitch'], position=[-0.5])
        target.header.stamp.sec = 7
        target_pub.publish(target)
        with _recorder(output, topics) as recorder:
            stiffness_pub = node.create_publisher(MuscleStiffness, '/muscle_stiffness', CONTROL_QOS)
            joint_pub = node.create_publisher(JointState, '/ground_truth/joint_states', CONTROL_QOS)
            clock_pub = node.create_publisher(Clock, '/clock', CONTROL_QOS)
            _wait_matched(node, [stiffness_pub, joint_pub, clock_pub, target_pub], recorder)
            time.sleep(0.5)  # let the matched subscriptions settle before the volatile messages
            for k in range(5):
                m = MuscleStiffness(name=['a', 'b'], stiffness=[100.0 * k, 0.0], target_length=[0.1, 0.2],
                                    s=[-0.01, 0.02 * k])
                m.header.stamp.nanosec = 1000 * (k + 1)
                stiffness_pub.publish(m)
                joint_pub.publish(JointState(name=['elbow_pitch'], position=[0.1 * k]))
                c = Clock()
                c.clock.sec = k
                clock_pub.publish(c)
                rclpy.spin_once(node, timeout_sec=0.02)
            time.sleep(1.0)
            recorder.send_signal(stop_signal)
            out, _ = recorder.communicate(timeout=20)
    assert recorder.returncode == 0, out

    with open(output, 'rb') as f:
        reader = make_reader(f)
        header = reader.get_header()
        summary = reader.get_summary()
    assert header.profile == 'ros2'
    schemas = {s.name: s for s in summary.schemas.values()}
    assert schemas['aic_interfaces/msg/MuscleStiffness'].encoding == 'ros2msg'
    assert 'MSG: std_msgs/Header' in schemas['aic_interfaces/msg/MuscleStiffness'].data.decode()
    assert 'MSG: builtin_interfaces/Time' in schemas['sensor_msgs/msg/JointState'].data.decode()
    assert {c.topic: c.message_encoding for c in summary.channels.values()} == {t: 'cdr' for t in topics}

    by_topic = {}
    for m in read_ros2_messages(str(output)):
        by_topic.setdefault(m.channel.topic, []).append(m.ros_msg)
        assert m.log_time_ns == m.publish_time_ns
    assert len(by_topic['/muscle_stiffness']) == 5
    assert len(by_topic['/ground_truth/joint_states']) == 5
    assert len(by_topic['/clock']) == 5
    assert len(by_topic['/target_posture']) == 1
    last = by_topic['/muscle_stiffness'][-1]
    assert list(last.name) == ['a', 'b']
    assert list(last.stiffness) == [400.0, 0.0]
    assert list(last.s) == pytest.approx([-0.01, 0.08])
    assert last.header.stamp.nanosec == 5000
    assert [m.position[0] for m in by_topic['/ground_truth/joint_states']] == pytest.approx(
        [0.0, 0.1, 0.2, 0.3, 0.4])
    assert [m.clock.sec for m in by_topic['/clock']] == [0, 1, 2, 3, 4]
    assert by_topic['/target_posture'][0].header.stamp.sec == 7
    assert by_topic['/target_posture'][0].position[0] == pytest.approx(-0.5)


@pytest.mark.parametrize('stop_signal', [signal.SIGINT, signal.SIGTERM])
def test_stop_while_messages_stream_keeps_a_valid_file_with_every_message_before_it(tmp_path, stop_signal):
    """The signal arrives while the recorder writes and compresses chunks (116-wide joint states at about
    1 kHz, 1 MB chunks every few hundred messages), and publishing goes on after it. The file must be
    complete (summary readable) and hold an unbroken run of messages from the first one to at least the last
    one published before the signal."""
    output = tmp_path / 'bag.mcap'
    names = [f'muscle_{i:03d}' for i in range(116)]
    with ros_node('recorder_stream_publisher') as node, \
            _recorder(output, ['/ground_truth/joint_states']) as recorder:
        publisher = node.create_publisher(JointState, '/ground_truth/joint_states', CONTROL_QOS)
        _wait_matched(node, [publisher], recorder)
        time.sleep(0.5)
        published_before_signal = None
        start = time.monotonic()
        for k in range(1500):
            message = JointState(name=names, position=[float(k)] * 116, velocity=[0.5] * 116,
                                 effort=[float(i) for i in range(116)])
            message.header.stamp.sec = k
            publisher.publish(message)
            if published_before_signal is None and time.monotonic() - start > 0.7:
                recorder.send_signal(stop_signal)
                published_before_signal = k + 1
            time.sleep(0.001)
        out, _ = recorder.communicate(timeout=30)
    assert recorder.returncode == 0, out
    assert published_before_signal is not None

    with open(output, 'rb') as f:
        summary = make_reader(f).get_summary()
    assert summary is not None and summary.statistics.message_count > 0
    stamps = [m.ros_msg.header.stamp.sec for m in read_ros2_messages(str(output))]
    assert len(stamps) == summary.statistics.message_count
    assert stamps == list(range(len(stamps))), 'a message is missing or out of order'
    assert len(stamps) >= published_before_signal, (len(stamps), published_before_signal)


def test_keep_every_records_every_nth_tick_by_stamp_and_every_target(tmp_path):
    """keep_every 3: of the 7 clock ticks 0..6, with ticks 1 and 3 re-sent (as the lockstep sim does when an
    answer is late), ticks 0, 3 and 6 are recorded, each once; the latched targets all."""
    output = tmp_path / 'bag.mcap'
    with ros_node('recorder_keep_every_publisher') as node:
        target_pub = CommandPublisher(node, JointState, '/target_posture')
        for k in range(2):
            target = JointState(name=['elbow_pitch'], position=[-0.1 * k])
            target.header.stamp.sec = k + 1
            target_pub.publish(target)
        with _recorder(output, ['/clock', '/target_posture'], 'keep_every:=3') as recorder:
            clock_pub = node.create_publisher(Clock, '/clock', CONTROL_QOS)
            _wait_matched(node, [clock_pub, target_pub], recorder)
            time.sleep(0.5)
            for k in (0, 1, 1, 2, 3, 3, 4, 5, 6):
                c = Clock()
                c.clock.sec = k
                clock_pub.publish(c)
                rclpy.spin_once(node, timeout_sec=0.02)
            time.sleep(1.0)
            recorder.send_signal(signal.SIGINT)
            out, _ = recorder.communicate(timeout=20)
    assert recorder.returncode == 0, out
    by_topic = {}
    for m in read_ros2_messages(str(output)):
        by_topic.setdefault(m.channel.topic, []).append(m.ros_msg)
    assert [m.clock.sec for m in by_topic['/clock']] == [0, 3, 6]
    assert [m.header.stamp.sec for m in by_topic['/target_posture']] == [1, 2]


def _ask_matched(node, client, pairs):
    from aic_interfaces.srv import CheckPublishersMatched
    request = CheckPublishersMatched.Request(topic=[t for t, _ in pairs], publisher_node=[n for _, n in pairs])
    future = client.call_async(request)
    rclpy.spin_until_future_complete(node, future, timeout_sec=10.0)
    assert future.done(), 'no answer from check_matched'
    return future.result()


def test_check_matched_says_when_the_first_message_of_a_named_publisher_will_be_recorded(tmp_path):
    from aic_interfaces.srv import CheckPublishersMatched
    output = tmp_path / 'bag.mcap'
    with ros_node('recorder_check_publisher') as node, _recorder(output, ['/muscle_stiffness']) as recorder:
        client = node.create_client(CheckPublishersMatched, '/mcap_recorder/check_matched')
        assert client.wait_for_service(timeout_sec=30.0), 'recorder service never came up'
        refused = _ask_matched(node, client, [('/muscle_stiffness', 'ghost_node'), ('/clock', 'ghost_node')])
        assert not refused.success
        assert '/muscle_stiffness: no ghost_node' in refused.message
        assert '/clock: not subscribed' in refused.message
        uneven = CheckPublishersMatched.Request(topic=['/muscle_stiffness'], publisher_node=[])
        future = client.call_async(uneven)
        rclpy.spin_until_future_complete(node, future, timeout_sec=10.0)
        assert not future.result().success and 'expected one node per topic' in future.result().message

        publisher = node.create_publisher(MuscleStiffness, '/muscle_stiffness', CONTROL_QOS)
        end = time.monotonic() + 30.0
        while not _ask_matched(node, client, [('/muscle_stiffness', 'recorder_check_publisher')]).success:
            assert time.monotonic() < end, 'the recorder never matched the publisher'
            time.sleep(0.02)
        # No settling time: once the recorder says matched, the very first message must be recorded.
        first = MuscleStiffness(name=['a'], stiffness=[1.0], target_length=[0.1], s=[-0.01])
        first.header.stamp.nanosec = 42
        publisher.publish(first)
        time.sleep(1.0)
        recorder.send_signal(signal.SIGINT)
        out, _ = recorder.communicate(timeout=20)
    assert recorder.returncode == 0, out
    stamps = [m.ros_msg.header.stamp.nanosec for m in read_ros2_messages(str(output))]
    assert stamps == [42]


def test_lockstep_accounts_for_every_tick_and_reports_its_progress(tmp_path):
    """Lockstep, 200 ticks 2 ms apart: states of every tick, estimates without ticks 30-39 (lost on the way,
    as a writer whose history overflowed loses them). By hand: 10 estimates missing, none of the states; the
    progress (the newest tick both topics reached) is reported on /mcap_recorder/recorded each time it has
    advanced 50 ticks (a quarter of RECORDER_WINDOW_TICKS, 200): at ticks 0, 50, 100 and 150 (tick 40, the
    first estimate after the gap, is 40 ticks past 0)."""
    from builtin_interfaces.msg import Time

    from aic_common.node.qos import RECORDER_PROGRESS_QOS
    from aic_interfaces.msg import MuscleState

    output = tmp_path / 'bag.mcap'
    period_ns = 2_000_000
    lost = set(range(30, 40))
    topics = ['/muscle_states', '/estimated_joint_states']
    with ros_node('recorder_ledger_publisher') as node, _recorder(output, topics) as recorder:
        reports = []
        node.create_subscription(Time, '/mcap_recorder/recorded',
                                 lambda m: reports.append(m.sec * 1_000_000_000 + m.nanosec), RECORDER_PROGRESS_QOS)
        state_pub = node.create_publisher(MuscleState, '/muscle_states', CONTROL_QOS)
        estimate_pub = node.create_publisher(JointState, '/estimated_joint_states', CONTROL_QOS)
        _wait_matched(node, [state_pub, estimate_pub], recorder)
        while node.count_publishers('/mcap_recorder/recorded') == 0:
            rclpy.spin_once(node, timeout_sec=0.05)
        time.sleep(0.5)
        for k in range(200):
            stamp_ns = 5_000_000_000 + k * period_ns
            state = MuscleState(name=['a'], length=[0.1], velocity=[0.0], tension=[20.0], temperature=[25.0],
                                current=[0.0], status=[0])
            state.header.stamp.sec, state.header.stamp.nanosec = divmod(stamp_ns, 1_000_000_000)
            state_pub.publish(state)
            if k not in lost:
                estimate = JointState(name=['elbow_pitch'], position=[0.0])
                estimate.header.stamp = state.header.stamp
                estimate_pub.publish(estimate)
            rclpy.spin_once(node, timeout_sec=0.005)
        end = time.monotonic() + 10.0
        while len(reports) < 4 and time.monotonic() < end:
            rclpy.spin_once(node, timeout_sec=0.05)
        recorder.send_signal(signal.SIGINT)
        out, _ = recorder.communicate(timeout=20)
    assert recorder.returncode == 0, out
    assert [(r - 5_000_000_000) // period_ns for r in reports] == [0, 50, 100, 150]
    with open(output, 'rb') as f:
        record = {m.name: dict(m.metadata) for m in make_reader(f).iter_metadata()}['aic_recorder']
    assert record['lockstep'] == 'true'
    assert (record['ticks /muscle_states'], record['missing /muscle_states']) == ('200', '0')
    assert (record['ticks /estimated_joint_states'], record['missing /estimated_joint_states']) == ('190', '10')
    assert 0.0 < float(record['cpu_share']) < 2.0
    assert "ticks missing: {'/estimated_joint_states': 10}" in out
