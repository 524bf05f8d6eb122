"""Both nodes in one process with a fake sim and a fake AIC: /muscle_commands answers every /muscle_states
stamp, a re-sent tick gets the cached command, and malformed input is dropped. Then each node alone, its
callbacks driven directly: bad input of every kind is counted and never paired or applied."""

import math

import pytest
import rclpy
from rclpy.executors import SingleThreadedExecutor

from aic_common.node.qos import CONTROL_QOS
from aic_common.stamps import ns_to_stamp, stamp_to_ns
from aic_common.testing import nodes_alone
from aic_interfaces.msg import MuscleCommand, MuscleState, MuscleStiffness, MuscleTension
from aic_msc.motor_current_controller import MotorCurrentController
from aic_msc.muscle_stiffness_controller import MuscleStiffnessController
from kengoro_description import load_description

NAMES = load_description('elbow').muscle_names
TPC = load_description('elbow').module.tension_per_current()


def states(ns, tension):
    m = MuscleState()
    ns_to_stamp(ns, m.header.stamp)
    m.name = list(NAMES)
    m.length = [0.20] * len(NAMES)
    m.velocity = [0.0] * len(NAMES)
    m.tension = list(tension)
    m.temperature = [25.0] * len(NAMES)
    m.current = [0.0] * len(NAMES)
    return m


def stiffness(ns, k, target_length):
    m = MuscleStiffness()
    ns_to_stamp(ns, m.header.stamp)
    m.name = list(NAMES)
    m.stiffness = list(k)
    m.target_length = list(target_length)
    m.s = [0.0] * len(NAMES)
    return m


def test_nodes_answer_every_tick_with_its_stamp():
    """The MSC on the stiffness of the same tick (pipelined false); the pipelined pairing below."""
    rclpy.init(args=['--ros-args', '-p', 'pipelined:=false', '-p', 'lockstep:=true'])
    try:
        msc, mcc = MuscleStiffnessController(), MotorCurrentController()
        fake = rclpy.create_node('fake_sim_and_aic')
        got = []
        fake.create_subscription(MuscleCommand, '/muscle_commands', got.append, CONTROL_QOS)
        pub_states = fake.create_publisher(MuscleState, '/muscle_states', CONTROL_QOS)
        pub_stiff = fake.create_publisher(MuscleStiffness, '/muscle_stiffness', CONTROL_QOS)
        ex = SingleThreadedExecutor()
        for n in (msc, mcc, fake):
            ex.add_node(n)
        for _ in range(200):   # discovery
            ex.spin_once(timeout_sec=0.02)
            if pub_states.get_subscription_count() == 2 and pub_stiff.get_subscription_count() == 1 \
                    and fake.count_publishers('/muscle_commands') == 1:
                break

        def tick(ns, k_stiff, tension):
            n_before = len(got)
            pub_states.publish(states(ns, tension))
            pub_stiff.publish(stiffness(ns, k_stiff, [0.19, 0.21, 0.20]))
            for _ in range(500):
                ex.spin_once(timeout_sec=0.01)
                if len(got) > n_before:
                    break
            return got[-1] if len(got) > n_before else None

        base = 5_000_000_000
        # first tick, measured tension = target: triceps 0.01 m longer than target with K=1000 -> 30 N
        first = tick(base, [1000.0, 1000.0, 0.0], [29.6133, 19.6133, 19.6133])
        assert first is not None and stamp_to_ns(first.header.stamp) == base
        assert list(first.name) == NAMES
        assert abs(first.current[0] - 29.6133 / TPC) < 1e-9   # first tick: no shaping, no integral
        assert abs(first.current[1] - 19.6133 / TPC) < 1e-9   # shorter than target: T_bias
        # re-sent tick: the cached command, unchanged
        again = tick(base, [5000.0, 5000.0, 5000.0], [0.0, 0.0, 0.0])
        assert again is not None and stamp_to_ns(again.header.stamp) == base
        assert list(again.current) == list(first.current)
        # next ticks carry their own stamps
        for k in range(1, 4):
            cmd = tick(base + k * 2_000_000, [1000.0, 1000.0, 0.0], [29.6133, 19.6133, 19.6133])
            assert cmd is not None and stamp_to_ns(cmd.header.stamp) == base + k * 2_000_000
        # malformed stiffness (negative) is dropped: no command for that tick
        bad = tick(base + 10_000_000, [-1.0, 0.0, 0.0], [20.0, 20.0, 20.0])
        assert bad is None
        assert msc.rejects.counts['/muscle_stiffness'] == 1
        for n in (msc, mcc, fake):
            n.destroy_node()
    finally:
        rclpy.try_shutdown()


@pytest.fixture
def current_node():
    """The current controller alone (lockstep), its callbacks driven directly; commands go to ``published``."""
    with nodes_alone(MotorCurrentController, args=['--ros-args', '-p', 'lockstep:=true']) as (node,):
        yield node


def tension_targets(ns, tension, names=None):
    m = MuscleTension()
    ns_to_stamp(ns, m.header.stamp)
    m.name = list(names or NAMES)
    m.tension = list(tension)
    return m


def test_current_controller_drops_bad_targets_and_states(current_node):
    node = current_node
    t1, t2, t0 = 1_000_000_000, 1_002_000_000, 998_000_000
    held = [30.0, 20.0, 20.0]   # N, measured = target: the command is the feedforward current alone
    node.on_states(states(t1, held))
    node.on_targets(tension_targets(t1, held))
    assert len(node.published) == 1
    first = list(node.published[0].current)
    assert first == pytest.approx([t / TPC for t in held])

    bad_targets = [
        (tension_targets(t2, [30.0, 600.0, 20.0]), 'tension of brachialis = 600 N outside [0, 539.3] N'),
        (tension_targets(t2, [30.0, -1.0, 20.0]), 'tension of brachialis = -1 N outside [0, 539.3] N'),
        (tension_targets(t2, [30.0, math.nan, 20.0]), 'tension has non-finite values'),
        (tension_targets(t2, [30.0, 20.0]), 'tension has 2 entries for 3 names'),
        (tension_targets(t2, [30.0, 20.0, 20.0], names=list(reversed(NAMES))), 'not in the description order'),
        (tension_targets(t2, [30.0, 20.0, 20.0], names=[NAMES[0], NAMES[1], 'deltoid']), "unknown ['deltoid']"),
        (tension_targets(t0, [30.0, 20.0, 20.0]), 'out-of-order stamp 998000000 ns'),
    ]
    for count, (msg, fragment) in enumerate(bad_targets, start=1):
        node.on_targets(msg)
        assert node.rejects.counts['/muscle_tension_targets'] == count
        assert fragment in node.rejects.last_reason['/muscle_tension_targets']
    # None of them was stored for pairing: the states of t2 find no targets, so nothing is commanded.
    node.on_states(states(t2, held))
    assert len(node.published) == 1

    bad_states = [(states(t2, [20.0, 560.0, 20.0]), 'tension of brachialis = 560 N outside [0, 539.3] N'),
                  (states(t2, [20.0, math.inf, 20.0]), 'tension has non-finite values'),
                  (states(t0, [20.0] * 3), 'out-of-order stamp 998000000 ns')]
    hot = states(t2, [20.0] * 3)
    hot.temperature = [25.0, 25.0, 151.0]
    bad_states.append((hot, 'temperature of biceps_brachii = 151 degC outside [-40, 150] degC'))
    over_current = states(t2, [20.0] * 3)
    over_current.current = [0.0, -10.5, 0.0]
    bad_states.append((over_current, 'current of brachialis = -10.5 A outside [-10, 10] A'))
    for count, (msg, fragment) in enumerate(bad_states, start=1):
        node.on_states(msg)
        assert node.rejects.counts['/muscle_states'] == count
        assert fragment in node.rejects.last_reason['/muscle_states']
    assert len(node.published) == 1

    # Valid targets for t2 pair with the valid states of t2 (received before the bad ones): one command,
    # computed from the valid numbers only. Nothing changed, so it is the first command again (a bad
    # message reaching the integral or the target shaping would show here).
    node.on_targets(tension_targets(t2, held))
    assert len(node.published) == 2
    assert stamp_to_ns(node.published[1].header.stamp) == t2
    assert list(node.published[1].current) == pytest.approx(first, abs=1e-12)


@pytest.fixture
def stiffness_node():
    with nodes_alone(MuscleStiffnessController,
                     args=['--ros-args', '-p', 'pipelined:=false', '-p', 'lockstep:=true']) as (node,):
        yield node


def test_pipelined_stiffness_controller_answers_each_state_with_the_previous_ticks_stiffness():
    """Default lockstep: tick 0 with its own stiffness; tick k with the stiffness of tick k-1, waiting for
    it if it is still in flight; the stiffness of tick k itself is not used for tick k."""
    t0, t1, t2, t3 = 1_000_000_000, 1_002_000_000, 1_004_000_000, 1_006_000_000
    with nodes_alone(MuscleStiffnessController, args=['--ros-args', '-p', 'lockstep:=true']) as (node,):
        node.on_states(states(t0, [20.0] * 3))
        assert node.published == []
        node.on_stiffness(stiffness(t0, [1000.0, 1000.0, 0.0], [0.19, 0.21, 0.20]))
        # triceps 0.01 m longer than its 0.19 m target at K = 1000 N/m: T_bias + 10 N
        assert list(node.published[0].tension) == pytest.approx([19.6133 + 10.0, 19.6133, 19.6133])
        node.on_stiffness(stiffness(t1, [3000.0, 1000.0, 0.0], [0.19, 0.21, 0.20]))
        node.on_states(states(t1, [20.0] * 3))
        assert stamp_to_ns(node.published[1].header.stamp) == t1
        assert node.published[1].tension[0] == pytest.approx(19.6133 + 10.0)   # tick 0's K, not tick 1's
        node.on_states(states(t2, [20.0] * 3))
        assert stamp_to_ns(node.published[2].header.stamp) == t2
        assert node.published[2].tension[0] == pytest.approx(19.6133 + 30.0)
        node.on_states(states(t3, [20.0] * 3))        # tick 2's stiffness not there yet: no answer
        assert len(node.published) == 3
        node.on_stiffness(stiffness(t2, [2000.0, 1000.0, 0.0], [0.19, 0.21, 0.20]))
        assert stamp_to_ns(node.published[3].header.stamp) == t3
        assert node.published[3].tension[0] == pytest.approx(19.6133 + 20.0)
        assert node.stale_ticks == 0
