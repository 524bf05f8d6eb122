"""A client of /target_posture in a process of its own, for test_command_qos: what a user's node, `ros2
topic pub` or `ros2 topic echo` is to the graph.

    python command_client.py publish POSITION SUBSCRIBERS   # rclpy's default QoS (depth 10: reliable,
                                                             # volatile), once SUBSCRIBERS have matched
    python command_client.py echo COUNT          # rclpy's default QoS; prints each position received
    python command_client.py controller COUNT    # create_command_subscription, as the controllers do

Each waits at most TIMEOUT s, prints what it got (one position per line) and exits 0, or 1 on a timeout. The
test reads its whole output, rclpy's log lines included (a warning goes to stderr)."""

import sys
import time

import rclpy
from sensor_msgs.msg import JointState

from aic_common.node.qos import create_command_subscription

TIMEOUT = 20.0
"""s; discovery on loopback takes well under a second."""
LINGER = 1.0
"""s a publisher stays after its subscriber matched: a warning about a subscription comes at discovery."""


def spin_until(node, condition, timeout=TIMEOUT) -> bool:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline and not condition():
        rclpy.spin_once(node, timeout_sec=0.05)
    return condition()


def main(role: str, value: str, subscribers: str = '1') -> int:
    rclpy.init()
    node = rclpy.create_node(f'command_client_{role}')
    received = []
    try:
        if role == 'publish':
            publisher = node.create_publisher(JointState, '/target_posture', 10)
            # Volatile: a subscriber matched after the publish would never see it, so wait for all of them.
            if not spin_until(node, lambda: publisher.get_subscription_count() >= int(subscribers)):
                return 1
            publisher.publish(JointState(name=['elbow_pitch'], position=[float(value)]))
            spin_until(node, lambda: False, LINGER)
            return 0 if publisher.wait_for_all_acked(rclpy.duration.Duration(seconds=TIMEOUT)) else 1
        if role == 'echo':
            node.create_subscription(JointState, '/target_posture', lambda m: received.append(m.position[0]), 10)
        else:
            create_command_subscription(node, JointState, '/target_posture', lambda m: received.append(m.position[0]))
        ok = spin_until(node, lambda: len(received) >= int(value))
        spin_until(node, lambda: False, LINGER)      # a duplicate would arrive now
        for position in received:
            print(position, flush=True)
        return 0 if ok else 1
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


if __name__ == '__main__':
    sys.exit(main(*sys.argv[1:]))
