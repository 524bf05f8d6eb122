"""joint_angle_ekf node: one estimate per /muscle_states stamp, re-sent ticks get the cached estimate,
malformed, out-of-range and out-of-order states are dropped before the filter and counted."""

import math

import pytest
import rclpy
from rclpy.executors import SingleThreadedExecutor
from sensor_msgs.msg import JointState

from aic_common.checks.validation import KNOWN_STATUS_FLAGS
from aic_common.node.qos import CONTROL_QOS
from aic_common.stamps import ns_to_stamp, stamp_to_ns
from aic_common.testing import nodes_alone
from aic_estimator.joint_angle_ekf_node import JointAngleEkfNode
from aic_interfaces.msg import MuscleState
from kengoro_description import GeometricModel, load_description

DESCRIPTION = load_description('elbow')
GEOMETRIC = GeometricModel(DESCRIPTION)


def states(ns, theta, names=None):
    m = MuscleState()
    ns_to_stamp(ns, m.header.stamp)
    n = len(DESCRIPTION.muscle_names)
    m.name = list(names or DESCRIPTION.muscle_names)
    m.length = GEOMETRIC.muscle_lengths([theta]).tolist()
    m.velocity, m.tension, m.temperature, m.current = [0.0] * n, [20.0] * n, [25.0] * n, [0.0] * n
    return m


def test_ekf_node():
    rclpy.init(args=['--ros-args', '-p', 'lockstep:=true'])
    nodes = []
    try:
        ekf = JointAngleEkfNode()
        fake = rclpy.create_node('fake_sim')
        nodes += [ekf, fake]
        got = []
        fake.create_subscription(JointState, '/estimated_joint_states', got.append, CONTROL_QOS)
        pub = fake.create_publisher(MuscleState, '/muscle_states', CONTROL_QOS)
        ex = SingleThreadedExecutor()
        for n in nodes:
            ex.add_node(n)

        def spin_until(condition, cycles=300):
            for _ in range(cycles):
                if condition():
                    return True
                ex.spin_once(timeout_sec=0.01)
            return condition()

        assert spin_until(lambda: pub.get_subscription_count() == 1
                          and fake.count_publishers('/estimated_joint_states') == 1)
        base = 2_000_000_000
        for k in range(60):
            pub.publish(states(base + k * 10_000_000, -1.0))
            assert spin_until(lambda k=k: len(got) == k + 1)
            assert stamp_to_ns(got[-1].header.stamp) == base + k * 10_000_000
        assert list(got[-1].name) == DESCRIPTION.joint_names
        assert abs(got[-1].position[0] + 1.0) < 0.01  # from 0 rad to the true -1 rad
        pub.publish(states(base + 59 * 10_000_000, -0.2))   # re-sent tick: cached estimate
        assert spin_until(lambda: len(got) == 61)
        assert list(got[-1].position) == list(got[-2].position)
        pub.publish(states(base + 60 * 10_000_000, -1.0, names=['a', 'b', 'c']))
        assert spin_until(lambda: ekf.rejects.counts.get('/muscle_states') == 1)
        assert len(got) == 61
    finally:
        for n in nodes:
            n.destroy_node()
        rclpy.try_shutdown()


@pytest.fixture
def ekf_node():
    """The node alone, its callback driven directly; what it publishes is collected in ``published``."""
    with nodes_alone(JointAngleEkfNode, args=['--ros-args', '-p', 'lockstep:=true']) as (node,):
        yield node


def corrupt(msg, field, index, value):
    values = list(getattr(msg, field))
    values[index] = value
    setattr(msg, field, values)
    return msg


BAD_STATES = [
    # (what is wrong, how, a fragment the error must contain)
    ('NaN length', lambda m: corrupt(m, 'length', 1, math.nan), 'length has non-finite values'),
    ('infinite velocity', lambda m: corrupt(m, 'velocity', 2, math.inf), 'velocity has non-finite values'),
    ('zero length', lambda m: corrupt(m, 'length', 0, 0.0), 'length of triceps_brachii = 0 m outside (0, 2] m'),
    ('3 m length', lambda m: corrupt(m, 'length', 2, 3.0), 'length of biceps_brachii = 3 m outside'),
    ('negative tension', lambda m: corrupt(m, 'tension', 1, -0.5), 'tension of brachialis = -0.5 N outside'),
    ('tension above the 539.3 N load cell', lambda m: corrupt(m, 'tension', 1, 540.0), 'outside [0, 539.3] N'),
    ('200 degC', lambda m: corrupt(m, 'temperature', 0, 200.0), 'temperature of triceps_brachii = 200 degC'),
    ('11 A', lambda m: corrupt(m, 'current', 0, 11.0), 'current of triceps_brachii = 11 A outside [-10, 10] A'),
    ('short array', lambda m: setattr(m, 'tension', [20.0, 20.0]) or m, 'tension has 2 entries for 3 names'),
    ('status of 2 entries', lambda m: setattr(m, 'status', [0, 0]) or m, 'status has 2 entries for 3 names'),
    ('unknown status flag', lambda m: setattr(m, 'status', [0, 8, 0]) or m, 'status of brachialis = 8'),
    ('permuted names', lambda m: setattr(m, 'name', list(reversed(m.name))) or m, 'not in the description order'),
    ('unknown name', lambda m: setattr(m, 'name', ['triceps_brachii', 'brachialis', 'deltoid']) or m,
     "unknown ['deltoid'], missing ['biceps_brachii']"),
    ('duplicate name', lambda m: setattr(m, 'name', ['triceps_brachii', 'brachialis', 'brachialis']) or m,
     "duplicate names: ['brachialis']"),
    ('missing muscle', lambda m: states_without_biceps(m), "unknown [], missing ['biceps_brachii']"),
]


def states_without_biceps(msg):
    for field in ('name', 'length', 'velocity', 'tension', 'temperature', 'current'):
        setattr(msg, field, list(getattr(msg, field))[:2])
    return msg


def test_ekf_node_drops_bad_states_before_the_filter(ekf_node):
    node = ekf_node
    t1 = 1_000_000_000
    node.on_muscle_states(states(t1, -0.5))
    assert len(node.published) == 1 and node.ekf.last_time_ns == t1
    estimate = (list(node.published[0].position), list(node.published[0].velocity))
    t2 = t1 + 2_000_000
    for count, (what, change, fragment) in enumerate(BAD_STATES, start=1):
        node.on_muscle_states(change(states(t2, -0.5)))
        assert node.rejects.counts['/muscle_states'] == count, what
        assert fragment in node.rejects.last_reason['/muscle_states'], what
        assert len(node.published) == 1 and node.ekf.last_time_ns == t1, what   # nothing reached the filter
    n = len(BAD_STATES)
    node.on_muscle_states(states(t1 - 2_000_000, -0.5))            # older than the newest accepted
    assert node.rejects.counts['/muscle_states'] == n + 1
    assert node.rejects.last_reason['/muscle_states'].startswith('out-of-order stamp 998000000 ns')
    bad_stamp = states(t2, -0.5)
    bad_stamp.header.stamp.nanosec = 1_000_000_000                  # not a normalised builtin_interfaces/Time
    node.on_muscle_states(bad_stamp)
    assert node.rejects.last_reason['/muscle_states'] == 'stamp nanosec 1000000000 outside [0, 1e9)'
    assert len(node.published) == 1 and node.ekf.last_time_ns == t1
    assert (list(node.ekf.angles), list(node.ekf.velocities)) == estimate
    # The repeat of the newest stamp (a lockstep re-send) is not bad input: the cached estimate again.
    node.on_muscle_states(states(t1, -1.0))
    assert len(node.published) == 2 and node.published[1] is node.published[0]
    # A status with known flags, one per muscle, is valid; so is the next tick.
    good = states(t2, -0.5)
    good.status = [MuscleState.STATUS_SAFE_HOLD, 0, MuscleState.STATUS_TENSION_LIMITED | MuscleState.STATUS_DERATED]
    node.on_muscle_states(good)
    assert len(node.published) == 3 and node.ekf.last_time_ns == t2
    assert node.rejects.counts['/muscle_states'] == n + 2


def test_known_status_flags_are_the_message_constants():
    assert KNOWN_STATUS_FLAGS == (MuscleState.STATUS_SAFE_HOLD | MuscleState.STATUS_TENSION_LIMITED
                                  | MuscleState.STATUS_DERATED)
