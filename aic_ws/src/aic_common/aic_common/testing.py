"""Test support for the nodes' packages: nodes run alone in the test's process, their callbacks driven by
the test instead of DDS."""

import contextlib

import rclpy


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
            node.publisher.publish = node.published.append
            nodes.append(node)
        yield tuple(nodes)
    finally:
        for node in nodes:
            node.destroy_node()
        rclpy.try_shutdown()
