"""Command topics take both durabilities, each message once (aic_common.qos)."""

import time

import rclpy
from rclpy.qos import DurabilityPolicy
from sensor_msgs.msg import JointState

from aic_common.node_utils import make_executor
from aic_common.qos import COMMAND_QOS, TwinFilter, command_qos, create_command_subscription


def test_a_message_on_both_subscriptions_is_admitted_once_and_repeats_on_one_always():
    twins = TwinFilter(window=5.0)
    assert twins.admit(0, b'a', 0.0) and not twins.admit(1, b'a', 0.1)     # a latched writer's twin
    assert twins.admit(1, b'b', 0.2) and not twins.admit(0, b'b', 0.2)     # either order
    assert twins.admit(1, b'c', 0.3) and twins.admit(1, b'c', 0.4)         # a client sending it twice
    assert not twins.admit(0, b'c', 0.5) and not twins.admit(0, b'c', 0.5)  # ... each matched once
    assert twins.admit(0, b'c', 0.6)
    assert twins.admit(0, b'd', 0.0) and twins.admit(1, b'd', 6.0)         # older than the window: not a twin


def test_latched_and_default_qos_publishers_each_reach_a_command_subscriber_once():
    """Spun by the nodes' own executor (the EventsExecutor by default)."""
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
        executor = make_executor()
        executor.add_node(node)

        def spin_until(condition, timeout=10.0):
            deadline = time.monotonic() + timeout
            while time.monotonic() < deadline and not condition():
                executor.spin_once(timeout_sec=0.05)
            return condition()
        assert spin_until(lambda: latched.get_subscription_count() == 2 and default.get_subscription_count() == 1)
        assert spin_until(lambda: received == [-0.1])       # the latched history, once
        latched.publish(JointState(name=['elbow_pitch'], position=[-0.2]))
        default.publish(JointState(name=['elbow_pitch'], position=[-0.3]))
        default.publish(JointState(name=['elbow_pitch'], position=[-0.3]))
        assert spin_until(lambda: len(received) >= 4)
        time.sleep(0.2)
        spin_until(lambda: False, timeout=0.3)
        # Each once, though the latched writer matched both subscriptions; the client's repeat is kept.
        assert sorted(received) == [-0.3, -0.3, -0.2, -0.1]
        executor.shutdown()
        node.destroy_node()
    finally:
        rclpy.try_shutdown()


def test_every_latched_target_reaches_a_late_subscriber_however_many():
    """3000 stamped targets latched before the subscriber exists (three times COMMAND_QOS's depth; the
    learning run publishes 4920 up front, its writer deepened to their number by ``command_qos``, as
    run_experiment does), and a subscriber that starts taking them only 1 s later: it gets each of them
    once, in order. A KEEP_LAST reader of COMMAND_QOS's depth got the last 1000 (the bug this guards
    against)."""
    count = 3 * COMMAND_QOS.depth
    rclpy.init()
    try:
        node = rclpy.create_node('command_qos_many_test')
        latched = node.create_publisher(JointState, '/target_posture', command_qos(count))
        for k in range(count):
            message = JointState(name=['elbow_pitch'], position=[-0.001 * k])
            message.header.stamp.sec = k
            latched.publish(message)
        received = []
        create_command_subscription(node, JointState, '/target_posture',
                                    lambda m: received.append(m.header.stamp.sec))
        executor = make_executor()
        executor.add_node(node)
        time.sleep(1.0)                                       # a node still starting up
        deadline = time.monotonic() + 30.0
        while time.monotonic() < deadline and len(received) < count:
            executor.spin_once(timeout_sec=0.05)
        assert received == list(range(count))
        executor.shutdown()
        node.destroy_node()
    finally:
        rclpy.try_shutdown()
