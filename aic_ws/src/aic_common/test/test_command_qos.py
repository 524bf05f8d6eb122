"""Command topics take both durabilities, each message once (aic_common.qos)."""

import time

import rclpy
from rclpy.qos import DurabilityPolicy
from sensor_msgs.msg import JointState

from aic_common.qos import COMMAND_QOS, DuplicateFilter, create_command_subscription


def test_duplicate_filter_admits_each_key_once_and_forgets_the_oldest():
    duplicates = DuplicateFilter(capacity=3)
    assert duplicates.admit(10, 1) and not duplicates.admit(10, 1)
    assert duplicates.admit(10, 2) and duplicates.admit(11, 1)      # another sequence number, another time
    assert duplicates.admit(12, 1)                                  # (10, 1) drops out of the memory
    assert duplicates.admit(10, 1) and not duplicates.admit(12, 1)


def test_latched_and_default_qos_publishers_each_reach_a_command_subscriber_once():
    rclpy.init()
    try:
        node = rclpy.create_node('command_qos_test')
        latched = node.create_publisher(JointState, '/target_posture', COMMAND_QOS)
        early = JointState(name=['elbow_pitch'], position=[-0.1])
        latched.publish(early)                              # before the subscriber exists
        received = []
        subscriptions = create_command_subscription(node, JointState, '/target_posture',
                                                    lambda m: received.append(m.position[0]))
        assert [s.qos_profile.durability for s in subscriptions] == [DurabilityPolicy.TRANSIENT_LOCAL,
                                                                     DurabilityPolicy.VOLATILE]
        default = node.create_publisher(JointState, '/target_posture', 10)   # rclpy's default QoS

        def spin_until(condition, timeout=10.0):
            deadline = time.monotonic() + timeout
            while time.monotonic() < deadline and not condition():
                rclpy.spin_once(node, timeout_sec=0.05)
            return condition()
        assert spin_until(lambda: latched.get_subscription_count() == 2 and default.get_subscription_count() == 1)
        assert spin_until(lambda: received == [-0.1])       # the latched history, once
        latched.publish(JointState(name=['elbow_pitch'], position=[-0.2]))
        default.publish(JointState(name=['elbow_pitch'], position=[-0.3]))
        assert spin_until(lambda: len(received) >= 3)
        time.sleep(0.2)
        spin_until(lambda: False, timeout=0.3)
        assert sorted(received) == [-0.3, -0.2, -0.1]       # each once, though the latched one matched twice
        node.destroy_node()
    finally:
        rclpy.try_shutdown()
