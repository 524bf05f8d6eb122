"""send_posture: publish one target posture on /target_posture and its latched twin
(aic_common.node.qos.CommandPublisher), wait until a subscriber matched, linger so it is delivered, exit.
``send_posture elbow_pitch=-45 [--at 5.0]``."""

import sys
import time

import rclpy
from rclpy.node import Node
from rclpy.utilities import remove_ros_args
from sensor_msgs.msg import JointState

from aic_common.node.qos import CommandPublisher
from aic_common.node.robot_node import ROBOT_MODEL, declare_robot_model
from aic_common.stamps import ns_to_stamp
from kengoro_description import load_description

from .posture import parse_posture_args

POLL_PERIOD = 0.05
"""Wall time (s) between checks for a matched subscriber."""
PARAMETERS = ()
"""The parameters this node declares itself (aic_common.node.parameters): none; the posture is its command line."""
SHARED_PARAMETERS = (ROBOT_MODEL,)
"""``robot_model`` (``declare_robot_model``), the one parameter it has."""


class PostureSender(Node):
    def __init__(self, request):
        super().__init__('send_posture')
        model = declare_robot_model(self)
        known = load_description(model).joint_names
        unknown = [n for n in request.positions if n not in known]
        if unknown:
            raise ValueError(f'unknown joints {unknown}; {model} has {known}')
        self.request = request
        self.publisher = CommandPublisher(self, JointState, '/target_posture')
        message = JointState()
        message.name = list(request.positions)
        message.position = [float(v) for v in request.positions.values()]
        ns_to_stamp(round(request.at * 1e9), message.header.stamp)
        self.message = message

    def send(self) -> bool:
        """Publish, wait for a subscriber (up to the timeout), linger. Returns whether one matched."""
        self.publisher.publish(self.message)
        deadline = time.monotonic() + self.request.timeout
        while self.publisher.get_subscription_count() == 0:
            if time.monotonic() > deadline:
                return False
            rclpy.spin_once(self, timeout_sec=POLL_PERIOD)
        end = time.monotonic() + self.request.linger
        while time.monotonic() < end:
            rclpy.spin_once(self, timeout_sec=POLL_PERIOD)
        return True


def main(args=None):
    argv = remove_ros_args(sys.argv if args is None else args)[1:]
    request = parse_posture_args(argv)
    rclpy.init(args=args)
    node = None
    try:
        node = PostureSender(request)
        if not node.send():
            print(f'send_posture: no subscriber on /target_posture after {request.timeout:.1f} s '
                  '(is the controller running, with the same ROS_DOMAIN_ID?)', file=sys.stderr)
            sys.exit(1)
        degrees = ', '.join(f'{n}={v * 57.29577951308232:.2f} deg' for n, v in request.positions.items())
        print(f'send_posture: sent {degrees}' + (f' at sim time {request.at:.3f} s' if request.at else ''))
    except KeyboardInterrupt:
        sys.exit(130)
    except ValueError as error:
        print(f'send_posture: {error}', file=sys.stderr)
        sys.exit(2)
    finally:
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()


if __name__ == '__main__':
    main()
