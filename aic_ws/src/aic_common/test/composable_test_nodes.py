"""Nodes for the component container's tests, loaded by module path (package.module:Class), as a user's own
node is."""

from rclpy.node import Node
from std_msgs.msg import Empty

RAISE_TOPIC = '/composition_test/raise'
FAILURE_TEXT = 'deliberate failure in a callback'


class RaisingNode(Node):
    """Raises RuntimeError(FAILURE_TEXT) from its callback at the first message on RAISE_TOPIC."""

    def __init__(self, **node_options):
        super().__init__('raising_node', **node_options)
        self.create_subscription(Empty, RAISE_TOPIC, self.on_message, 10)

    def on_message(self, _message):
        raise RuntimeError(FAILURE_TEXT)
