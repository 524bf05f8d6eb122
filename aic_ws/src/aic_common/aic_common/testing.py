"""Test support for the nodes' packages: nodes run alone in the test's process, their callbacks driven by
the test instead of DDS."""

import contextlib

import rclpy
from rclpy.serialization import deserialize_message


def _collector(published: list, msg_type):
    """A stand-in for ``Publisher.publish`` that appends each message to ``published``, typed: serialized
    bytes (what the nodes publish per tick) are deserialized first. The same bytes object published again
    (a re-send from the node's cache) appends the same message object again."""
    last = {}

    def collect(msg):
        if isinstance(msg, bytes):
            if last.get('data') is not msg:
                last.update(data=msg, typed=deserialize_message(msg, msg_type))
            msg = last['typed']
        published.append(msg)
    return collect


@contextlib.contextmanager
def nodes_alone(*node_classes, args=None):
    """rclpy initialised (with ``args``, e.g. ``['--ros-args', '-p', 'lockstep:=false']``) and one node per
    class, yielded as a tuple. What each publishes on its ``publisher`` is collected, not sent, in
    ``node.published``. Everything is shut down afterwards, whatever the test did."""
    rclpy.init(args=args)
    nodes = []
    try:
        for node_class in node_classes:
            node = node_class()
            node.published = []
            node.publisher.publish = _collector(node.published, node.publisher.msg_type)
            nodes.append(node)
        yield tuple(nodes)
    finally:
        for node in nodes:
            node.destroy_node()
        rclpy.try_shutdown()


@contextlib.contextmanager
def ros_node(name: str):
    """rclpy initialised and one plain node ``name`` that talks over DDS, destroyed with its context whatever
    the test did: a node that a failed assertion left alive (its traceback holds it) would go on serving its
    latched messages to every later test of the process, which reuse the same domain id."""
    rclpy.init()
    node = rclpy.create_node(name)
    try:
        yield node
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
