"""joint_angle_ekf node: one estimate per /muscle_states stamp, re-sent ticks get the cached estimate,
malformed states are dropped."""

import rclpy
from aic_common.qos import CONTROL_QOS
from aic_common.sync import ns_to_stamp, stamp_to_ns
from aic_interfaces.msg import MuscleState
from rclpy.executors import SingleThreadedExecutor
from sensor_msgs.msg import JointState

from aic_estimator.joint_angle_ekf_node import JointAngleEkfNode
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
    rclpy.init()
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
            assert spin_until(lambda: len(got) == k + 1)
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
