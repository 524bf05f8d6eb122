"""Command topics: any client's commands and our tools' latched ones, each message once, and no writer or
reader that finds another incompatible (aic_common.node.qos)."""

import subprocess
import sys
import time
from pathlib import Path

from rclpy.qos import DurabilityPolicy
from sensor_msgs.msg import JointState

from aic_common.node.qos import COMMAND_QOS, CommandPublisher, TwinFilter, create_command_subscription
from aic_common.node.spin import make_executor
from aic_common.testing import ros_node

CLIENT = Path(__file__).with_name('command_client.py')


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
    with ros_node('command_qos_test') as node:
        latched = CommandPublisher(node, JointState, '/target_posture')
        early = JointState(name=['elbow_pitch'], position=[-0.1])
        latched.publish(early)                              # before the subscriber exists
        received = []
        subscriptions = create_command_subscription(node, JointState, '/target_posture',
                                                    lambda m: received.append(m.position[0]))
        assert [(s.topic_name, s.qos_profile.durability) for s in subscriptions] == [
            ('/target_posture/latched', DurabilityPolicy.TRANSIENT_LOCAL),
            ('/target_posture', DurabilityPolicy.VOLATILE)]
        default = node.create_publisher(JointState, '/target_posture', 10)   # rclpy's default QoS
        executor = make_executor()
        executor.add_node(node)

        def spin_until(condition, timeout=10.0):
            deadline = time.monotonic() + timeout
            while time.monotonic() < deadline and not condition():
                executor.spin_once(timeout_sec=0.05)
            return condition()
        assert spin_until(lambda: latched.get_subscription_count() == 1 and default.get_subscription_count() == 1)
        assert spin_until(lambda: received == [-0.1])       # the latched history, once
        latched.publish(JointState(name=['elbow_pitch'], position=[-0.2]))
        default.publish(JointState(name=['elbow_pitch'], position=[-0.3]))
        default.publish(JointState(name=['elbow_pitch'], position=[-0.3]))
        assert spin_until(lambda: len(received) >= 4)
        time.sleep(0.2)
        spin_until(lambda: False, timeout=0.3)
        # Each once, though our tool sent it on both topics; the client's repeat is kept.
        assert sorted(received) == [-0.3, -0.3, -0.2, -0.1]
        executor.shutdown()


def test_every_latched_target_reaches_a_late_subscriber_however_many():
    """3000 stamped targets latched before the subscriber exists (three times COMMAND_QOS's depth; the
    learning run publishes 4920 up front, its writer deepened to their number by ``command_qos``, as
    run_experiment does), and a subscriber that starts taking them only 1 s later: it gets each of them
    once, in order. A KEEP_LAST reader of COMMAND_QOS's depth got the last 1000 (the bug this guards
    against)."""
    count = 3 * COMMAND_QOS.depth
    with ros_node('command_qos_many_test') as node:
        latched = CommandPublisher(node, JointState, '/target_posture', count)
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


def run_client(role: str, value) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, str(CLIENT), role, str(value)], capture_output=True, text=True,
                          timeout=60)


def received_positions(client: subprocess.CompletedProcess) -> list:
    return [float(line) for line in client.stdout.split()]


def assert_no_qos_warning(client: subprocess.CompletedProcess) -> None:
    output = client.stdout + client.stderr
    assert 'incompatible' not in output.lower(), output


def test_a_default_qos_client_in_its_own_process_is_heard_once_and_warned_of_nothing():
    """A user's node publishing with rclpy's default profile (as `ros2 topic pub` and rqt do): the controller's
    command subscription takes its command once, and the client logs no incompatible-QoS warning (with a
    TRANSIENT_LOCAL reader on /target_posture it logged "requesting incompatible QoS. No messages will be
    sent to it"). A default-profile viewer (`ros2 topic echo`) sees our tools' targets, warned of nothing."""
    with ros_node('command_qos_controller') as node:
        received = []
        create_command_subscription(node, JointState, '/target_posture', lambda m: received.append(m.position[0]))
        ours = CommandPublisher(node, JointState, '/target_posture')
        executor = make_executor()
        executor.add_node(node)
        # The client publishes once both readers of /target_posture have matched it: the controller's and the
        # viewer's (volatile both, as a client's: one matched later would miss it, a race of discovery).
        with subprocess.Popen([sys.executable, str(CLIENT), 'publish', '-0.7', '2'], stdout=subprocess.PIPE,
                              stderr=subprocess.PIPE, text=True) as publisher, \
                subprocess.Popen([sys.executable, str(CLIENT), 'echo', '2'], stdout=subprocess.PIPE,
                                 stderr=subprocess.PIPE, text=True) as viewer:
            deadline = time.monotonic() + 30.0
            while time.monotonic() < deadline and ours.publishers[0].get_subscription_count() < 2:
                executor.spin_once(timeout_sec=0.05)
            ours.publish(JointState(name=['elbow_pitch'], position=[-0.4]))
            while time.monotonic() < deadline and (publisher.poll() is None or viewer.poll() is None):
                executor.spin_once(timeout_sec=0.05)
            outputs = [subprocess.CompletedProcess(p.args, p.wait(), *p.communicate()) for p in (publisher, viewer)]
        for _ in range(10):
            executor.spin_once(timeout_sec=0.05)
        for client in outputs:
            assert client.returncode == 0, client.stderr
            assert_no_qos_warning(client)
        assert sorted(received) == [-0.7, -0.4]
        assert sorted(received_positions(outputs[1])) == [-0.7, -0.4]
        executor.shutdown()


def test_targets_latched_by_our_tools_reach_a_controller_that_starts_later_in_its_own_process():
    with ros_node('command_qos_tool') as node:
        ours = CommandPublisher(node, JointState, '/target_posture')
        for position in (-0.1, -0.2):
            ours.publish(JointState(name=['elbow_pitch'], position=[position]))
        client = run_client('controller', 2)          # starts after both were sent
        assert client.returncode == 0, client.stderr
        assert received_positions(client) == [-0.1, -0.2]      # each once, in order
        assert_no_qos_warning(client)
        ours.destroy()
