"""bench_relay: republish every MuscleState of ``input_topic`` unchanged on ``output_topic`` (CONTROL_QOS both
ways). One hop of the bare relay chain that ``relay_chain`` measures as the transport's baseline for the
graph's lockstep ticks per second: it costs what any node of the graph pays to receive and send a message in
rclpy (deserialise, serialise, the executor's turn) and nothing else. With ``raw`` the relay takes and
publishes the serialized bytes (no message object), as the graph's nodes do with their per-tick topics."""

from rclpy.node import Node

from aic_common.node.declaration import declare_parameters
from aic_common.node.parameters import ParameterSpec
from aic_common.node.qos import CONTROL_QOS
from aic_common.node.spin import spin_node
from aic_interfaces.msg import MuscleState

PARAMETERS = (
    ParameterSpec('input_topic', '/bench/hop0', 'Topic the MuscleState messages come in on.', read_only=True),
    ParameterSpec('output_topic', '/bench/hop1', 'Topic they are republished on.', read_only=True),
    ParameterSpec('raw', False, 'Relay the serialized bytes instead of message objects.', read_only=True),
)
"""The parameters this node declares, in order (aic_common.node.parameters)."""
SHARED_PARAMETERS = ()
"""None declared by a base class (a plain rclpy node)."""


class BenchRelay(Node):
    def __init__(self, **node_options):
        super().__init__('bench_relay', **node_options)
        parameters = declare_parameters(self, PARAMETERS)
        input_topic, output_topic, raw = parameters.input_topic, parameters.output_topic, parameters.raw
        if input_topic == output_topic:
            raise ValueError(f'input_topic and output_topic are both {input_topic}: the relay would feed itself')
        self.publisher = self.create_publisher(MuscleState, output_topic, CONTROL_QOS)
        # The publisher's own method as the callback: no Python frame of ours between take and publish, so the
        # hop costs no more than rclpy itself does.
        self.subscription = self.create_subscription(MuscleState, input_topic, self.publisher.publish,
                                                     CONTROL_QOS, raw=raw)


def main(args=None):
    spin_node(BenchRelay, args)


if __name__ == '__main__':
    main()
