"""Smoke test of the node's lockstep logic, driving its callbacks directly (no DDS delivery involved)."""

import time

import numpy as np
import pytest
import rclpy
from diagnostic_msgs.msg import DiagnosticStatus
from rclpy.parameter import Parameter
from rclpy.serialization import deserialize_message

from aic_common.constants import KGF
from aic_common.stamps import ns_to_stamp
from aic_interfaces.msg import MuscleCommand, MuscleState
from kengoro_sim import muscle_driver_sim_node as sim_node_module
from kengoro_sim.muscle_driver_sim_node import MuscleDriverSimNode


def typed(data: bytes) -> MuscleState:
    """The MuscleState the sim published as bytes."""
    return deserialize_message(data, MuscleState)


@pytest.fixture
def node(request):
    rclpy.init(args=['--ros-args', '-p', 'lockstep:=true', '-p', 'autostart:=false'])
    n = MuscleDriverSimNode()
    published = []
    def publish(data):
        msg = typed(data)
        published.append((msg.header.stamp.sec * 10**9 + msg.header.stamp.nanosec, np.array(msg.tension)))
    n.state_pub.publish = publish
    n.published = published
    yield n
    n.destroy_node()
    rclpy.try_shutdown()


def command(node, stamp_ns, currents):
    msg = MuscleCommand()
    ns_to_stamp(stamp_ns, msg.header.stamp)
    msg.name = list(node.muscle_names)
    msg.current = [float(c) for c in currents]
    return msg


def test_lockstep_advances_only_on_answers(node):
    assert node.get_parameter('lockstep').value is True and node.lockstep
    assert node.published == []                      # autostart false: nothing before ~/start
    node._on_command(command(node, 0, [0.2, 0.2, 0.2]))
    assert node.sim.substeps_done == 0               # not started: ignored
    node.start()
    assert [s for s, _ in node.published] == [0]     # tick 0
    node._on_command(command(node, 0, [0.2, 0.6, 0.6]))
    node._on_command(command(node, 0, [0.2, 0.6, 0.6]))   # a re-sent answer to tick 0: ignored
    node._on_command(command(node, 7, [0.2, 0.6, 0.6]))   # answers no tick: ignored
    assert [s for s, _ in node.published] == [0, 2_000_000]
    assert node.ignored_stamps == 3
    node._on_command(command(node, 2_000_000, [0.2, float('nan'), 0.6]))
    node._on_command(command(node, 2_000_000, [0.2, 11.0, 0.6]))  # above max_current 10 A
    bad_names = command(node, 2_000_000, [0.2, 0.6, 0.6])
    bad_names.name = list(reversed(bad_names.name))
    node._on_command(bad_names)
    assert node.rejects.counts['/muscle_commands'] == 3
    assert node.sim.substeps_done == 4
    node._on_command(command(node, 2_000_000, [0.2, 0.6, 0.6]))
    assert [s for s, _ in node.published] == [0, 2_000_000, 4_000_000]
    assert node.get_parameter('physics_timestep').type_ == Parameter.Type.DOUBLE


@pytest.fixture
def realtime_node(monkeypatch):
    """A real-time node whose wall clock is ``node.wall`` (s), stepped by calling the control timer."""
    rclpy.init(args=['--ros-args', '-p', 'lockstep:=false', '-p', 'autostart:=false',
                     '-p', 'command_timeout:=0.2'])
    n = MuscleDriverSimNode()
    n.wall = 1000.0
    monkeypatch.setattr(sim_node_module.time, 'monotonic', lambda: n.wall)
    n.published = []
    n.state_pub.publish = lambda data: n.published.append(
        (np.array(typed(data).tension), np.frombuffer(typed(data).status, dtype=np.uint8).copy()))
    yield n
    n.destroy_node()
    rclpy.try_shutdown()


def run_ticks(node, seconds):
    """Run the control timer for ``seconds`` of wall time (= sim time) at the control rate."""
    for _ in range(int(round(seconds * node.control_rate))):
        node.wall += node.control_period
        node._on_control_timer()


def test_watchdog_falls_back_to_safe_hold_and_resumes(realtime_node):
    """A current controller that stops sending: after command_timeout (0.2 s) every module holds the 2 kgf
    safe tension instead of the last 296 N command, says so in /muscle_states, and resumes control when
    commands return."""
    node = realtime_node
    hold = MuscleState.STATUS_SAFE_HOLD
    run_ticks(node, 0.1)
    assert all(status.tolist() == [hold] * 3 for _, status in node.published)   # no command yet
    node._on_command(command(node, 0, [3.0, 3.0, 3.0]))        # 3 A: 296 N per wire
    run_ticks(node, 0.15)                                      # within the timeout
    tension, status = node.published[-1]
    assert status.tolist() == [0, 0, 0]
    np.testing.assert_allclose(tension, 3.0 * node.sim.modules.tension_per_current, rtol=0.1)
    assert node.watchdog_trips == 0
    before = len(node.published)
    run_ticks(node, 0.8)                                       # 0.95 s without a command
    assert node.watchdog_trips == 1
    tension, status = node.published[-1]
    assert status.tolist() == [hold] * 3
    np.testing.assert_allclose(tension, 2.0 * KGF, atol=3.0)   # back at the safe tension, N
    # On the way down from 296 N no wire went slack (a slack wire snaps taut again). The lowest is the
    # biceps' swing below the 19.6 N it settles at: measured 10.2 N, 9.8 N since the triceps' relay point
    # re-drew the attachment offsets of the muscles after it (issue 28); slack is 0 N.
    assert min(t.min() for t, _ in node.published[before:]) > 5.0
    diagnostics = node.diagnostics.status()
    assert diagnostics.level == DiagnosticStatus.ERROR and 'safe hold' in diagnostics.message
    node._on_command(command(node, 0, [1.0, 1.0, 1.0]))
    # Read 0.15 s later, within the 0.2 s timeout: the equal pulls swing the forearm onto its extension stop
    # and the wires ring (130, 88, 101 N at 0.05, 0.1, 0.15 s). Since the triceps' relay re-drew the
    # attachment offsets the forearm rests at 3.4 deg in safe hold, not at the +5 deg stop, and reaches the
    # stop 0.1 s after control resumes: 78-114 N at that instant, 89-106 N at 0.15 s (measured).
    run_ticks(node, 0.15)
    tension, status = node.published[-1]
    assert status.tolist() == [0, 0, 0]
    np.testing.assert_allclose(tension, node.sim.modules.tension_per_current, rtol=0.15)
    assert node.watchdog_trips == 1
    assert node.diagnostics.status().level == DiagnosticStatus.OK    # the trip was reported already


def test_protection_flags_reach_muscle_states(realtime_node):
    """A command far above the driver's 50 kgf tension limit is cut to it, and the state says so."""
    node = realtime_node
    node._on_command(command(node, 0, [9.0, 1.0, 1.0]))        # 9 A would hold 887 N
    run_ticks(node, 0.15)
    tension, status = node.published[-1]
    assert status.tolist() == [MuscleState.STATUS_TENSION_LIMITED, 0, 0]
    assert tension[0] == pytest.approx(node.description.module.tension_limit, abs=25.0)
    assert node.safety_events['tension_limited'] == 1


def test_realtime_refuses_a_command_older_than_the_newest_applied(realtime_node):
    """Real time applies the newest command every tick: a late, older one must not replace it. The same
    stamp again is accepted (a re-send), a malformed stamp is not."""
    node = realtime_node
    node._on_command(command(node, 40_000_000, [3.0, 3.0, 3.0]))
    node._on_command(command(node, 38_000_000, [1.0, 1.0, 1.0]))     # answers an older tick: out of order
    assert node.rejects.counts['/muscle_commands'] == 1
    assert node.rejects.last_reason['/muscle_commands'].startswith('out-of-order stamp 38000000 ns')
    malformed = command(node, 42_000_000, [1.0, 1.0, 1.0])
    malformed.header.stamp.sec = -1
    node._on_command(malformed)
    assert node.rejects.counts['/muscle_commands'] == 2
    assert node.rejects.last_reason['/muscle_commands'] == 'negative stamp (-1 s)'
    np.testing.assert_array_equal(node._newest_currents, [3.0, 3.0, 3.0])
    run_ticks(node, 0.15)
    tension, status = node.published[-1]
    assert status.tolist() == [0, 0, 0]
    # The 3 A command (296 N static) is what pulls, not the refused 1 A (99 N).
    assert tension.min() > 200.0
    node._on_command(command(node, 40_000_000, [2.0, 2.0, 2.0]))     # the same stamp: accepted
    node._on_command(command(node, 44_000_000, [2.0, 2.0, 2.0]))
    assert node.rejects.counts['/muscle_commands'] == 2
    np.testing.assert_array_equal(node._newest_currents, [2.0, 2.0, 2.0])


def test_realtime_counts_missed_ticks_and_times_the_answers(realtime_node):
    """Every control tick expects the command answering the state of the tick before. A controller that
    answers each state 1.5 ms (wall) after it was published: latency 1.5 ms, no tick missed but the first
    (nothing had been published yet). One that answers every other state: half the ticks missed."""
    node = realtime_node

    def tick(answer: bool, delay: float = 0.0015):
        if answer:
            node.wall += delay
            node._on_command(command(node, node.sim.time_ns, [0.3, 0.3, 0.3]))
            node.wall += node.control_period - delay
        else:
            node.wall += node.control_period
        node._on_control_timer()

    tick(answer=False)
    for _ in range(100):
        tick(answer=True)
    assert node.missed_ticks == 1
    latency = node.command_latency.summary_ms()
    assert node.command_latency.count == 100
    assert 1.5 * 0.999 <= latency['p50'] <= 1.5 * 1.05 and latency['max'] == pytest.approx(1.5)  # 4.7 % bins
    for k in range(100):
        tick(answer=k % 2 == 0)
    assert node.missed_ticks == 1 + 50
    values = {kv.key: kv.value for kv in node.diagnostics.status().values}
    assert values['missed_ticks'] == '51'
    assert float(values['command_latency_ms p50']) == pytest.approx(1.5, rel=0.05)
    assert int(values['ticks']) == 201 and float(values['compute_ms p50']) > 0.0


def test_realtime_ticks_run_on_their_own_loop_and_stop_with_the_node():
    """Real time: started, the sim ticks without the executor being spun (its loop sleeps until each
    deadline), on the control period's grid of sim time; destroying the node ends the loop, and no tick
    follows."""
    rclpy.init(args=['--ros-args', '-p', 'lockstep:=false', '-p', 'control_rate:=250.0'])
    n = MuscleDriverSimNode()
    stamps = []
    n.state_pub.publish = lambda data: stamps.append(typed(data).header.stamp.sec * 10**9
                                                     + typed(data).header.stamp.nanosec)
    try:
        deadline = time.monotonic() + 30.0
        while len(stamps) < 20 and time.monotonic() < deadline:
            time.sleep(0.01)
        assert len(stamps) >= 20
        assert np.all(np.diff(stamps[:20]) == 4_000_000)           # 250 Hz: one 4 ms period per tick
        assert n._tick_thread.is_alive()
    finally:
        n.destroy_node()
        rclpy.try_shutdown()
    assert not n._tick_thread.is_alive()
    published = len(stamps)
    time.sleep(0.05)
    assert len(stamps) == published


def test_autostart_waits_for_the_named_subscriber_of_the_vision_frames():
    """With ``start_wait_for`` naming the learner on /vision/joint_states, the lockstep sim publishes
    nothing until that node is seen subscribed and matched (a frame lost before then left the learner's
    first slot undecided and the whole lockstep graph waiting, in CI); then it starts at tick 0 on
    its own. An entry that is neither 'node' nor 'node@/topic' is refused at start-up."""
    from sensor_msgs.msg import JointState
    rclpy.init(args=['--ros-args', '-p', 'lockstep:=true',
                     '-p', 'start_wait_for:=late_learner@/vision/joint_states'])
    n = MuscleDriverSimNode()
    stamps = []
    n.state_pub.publish = lambda data: stamps.append(typed(data).header.stamp.sec * 10**9
                                                     + typed(data).header.stamp.nanosec)
    learner = None
    try:
        deadline = time.monotonic() + 1.0
        while time.monotonic() < deadline:
            rclpy.spin_once(n, timeout_sec=0.05)
        assert stamps == [] and not n.started
        learner = rclpy.create_node('late_learner')
        learner.create_subscription(JointState, '/vision/joint_states', lambda msg: None, 10)
        deadline = time.monotonic() + 20.0
        while not n.started and time.monotonic() < deadline:
            rclpy.spin_once(n, timeout_sec=0.05)
        assert n.started and stamps[:1] == [0]
        assert n.vision_pub.get_subscription_count() >= 1
    finally:
        if learner is not None:
            learner.destroy_node()
        n.destroy_node()
        rclpy.try_shutdown()
    rclpy.init(args=['--ros-args', '-p', 'start_wait_for:=learner@vision'])
    try:
        with pytest.raises(ValueError, match="neither 'node' nor 'node@/topic'"):
            MuscleDriverSimNode()
    finally:
        rclpy.try_shutdown()


def test_lockstep_holds_a_tick_while_the_recorder_is_a_window_behind():
    """With ``recorder_progress_topic`` set, the sim publishes at most RECORDER_WINDOW_TICKS (200) ticks
    past the recorder's reported progress: answered at once, ticks 0..200 go out (200 ticks past the first,
    which stands for the progress before the first report), tick 201 is stepped and held; a report of tick
    100 releases it, and the sim then runs up to tick 300 and holds 301."""
    from builtin_interfaces.msg import Time

    rclpy.init(args=['--ros-args', '-p', 'lockstep:=true', '-p', 'autostart:=false',
                     '-p', 'recorder_progress_topic:=/mcap_recorder/recorded'])
    node = MuscleDriverSimNode()
    try:
        published = []
        node.state_pub.publish = lambda data: published.append(typed(data).header.stamp)
        period_ns = round(1e9 / node.control_rate)

        def answer_until_held():
            while True:
                newest = published[-1].sec * 10**9 + published[-1].nanosec
                node._on_command(command(node, newest, [0.2, 0.2, 0.2]))
                if published[-1].sec * 10**9 + published[-1].nanosec == newest:
                    return newest // period_ns      # the answer was taken, no tick came out: held

        node.start()
        assert answer_until_held() == 200
        assert node.sim.time_ns == 201 * period_ns and node.recorder_holds == 1
        progress = Time()
        ns_to_stamp(100 * period_ns, progress)
        node._on_recorder_progress(progress)
        assert published[-1].sec * 10**9 + published[-1].nanosec == 201 * period_ns
        assert answer_until_held() == 300
        assert node.recorder_holds == 2
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
