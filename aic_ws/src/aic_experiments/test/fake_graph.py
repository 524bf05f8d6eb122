"""Stand-ins for the graph's nodes, for testing launch_graph.sh and run_experiment without the real
controllers: ``python fake_graph.py <node_name> --ros-args ...``.

- muscle_driver_sim: after /muscle_driver_sim/start (or at once with autostart true) steps sim time by
  0.01 s per wall timer tick, publishing /clock, /muscle_states and /ground_truth/joint_states (the angle
  is the latest stamped target that applies);
- antagonist_inhibition / joint_space_controller: take /target_posture, answer each /muscle_states with
  /muscle_stiffness (resp. /muscle_tension_targets);
- any other name: a node that only spins.
FAKE_EXIT_NODE=<name> with FAKE_EXIT_AFTER=<wall s> makes that node exit with status 3 (a crash).
"""

import os
import sys

import rclpy
from rclpy.node import Node
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState
from std_srvs.srv import Trigger

from aic_common.node.matching import parse_start_wait_for, unmatched_subscriptions
from aic_common.node.qos import CONTROL_QOS, create_command_subscription
from aic_common.node.spin import spin_node
from aic_interfaces.msg import MuscleState, MuscleStiffness, MuscleTension

MUSCLES = ['triceps_brachii', 'brachialis', 'biceps_brachii']
TICK = 0.01


def _seconds(stamp):
    return stamp.sec + stamp.nanosec * 1e-9


class FakeNode(Node):
    def __init__(self, name):
        super().__init__(name, automatically_declare_parameters_from_overrides=True)
        self.targets = []
        if name == 'muscle_driver_sim':
            self.t_ns = 0
            self.running = bool(self.get_parameter_or('autostart', rclpy.Parameter('a', value=True)).value)
            self.clock_pub = self.create_publisher(Clock, '/clock', CONTROL_QOS)
            self.state_pub = self.create_publisher(MuscleState, '/muscle_states', CONTROL_QOS)
            self.truth_pub = self.create_publisher(JointState, '/ground_truth/joint_states', CONTROL_QOS)
            self.start_required = parse_start_wait_for(
                str(self.get_parameter_or('start_wait_for', rclpy.Parameter('w', value='')).value),
                ('/clock', '/muscle_states', '/ground_truth/joint_states'))
            self.create_service(Trigger, '/muscle_driver_sim/start', self.start)
            self.create_timer(0.002, self.step)
        elif name in ('antagonist_inhibition', 'joint_space_controller'):
            if name == 'antagonist_inhibition':
                self.out = self.create_publisher(MuscleStiffness, '/muscle_stiffness', CONTROL_QOS)
            else:
                self.out = self.create_publisher(MuscleTension, '/muscle_tension_targets', CONTROL_QOS)
            self.create_subscription(MuscleState, '/muscle_states', self.answer, CONTROL_QOS)
        # Last, as the real nodes do: a runner that sees this subscription has been announced the writers.
        if name in ('muscle_driver_sim', 'antagonist_inhibition', 'joint_space_controller'):
            create_command_subscription(self, JointState, '/target_posture', self.targets.append)
        exit_after = os.environ.get('FAKE_EXIT_AFTER')
        if os.environ.get('FAKE_EXIT_NODE') == name and exit_after:
            self.create_timer(float(exit_after), lambda: os._exit(3))

    def start(self, request, response):
        # As the real sim: refuse until every subscription it knows of is matched (the recorder's).
        unmatched = unmatched_subscriptions(self, (self.clock_pub, self.state_pub, self.truth_pub),
                                            self.start_required)
        # Unlike the real lockstep sim, this one runs on its own timer (a 2 s run in 0.4 s of wall time):
        # started before the fake controller is subscribed, the run could end with no answer recorded.
        answering = {info.node_name for info in self.get_subscriptions_info_by_topic('/muscle_states')}
        if not answering & {'antagonist_inhibition', 'joint_space_controller'}:
            unmatched = ', '.join(filter(None, [unmatched, '/muscle_states: no controller']))
        response.success = not unmatched
        response.message = f'subscriptions not yet matched: {unmatched}' if unmatched else 'started'
        self.running = self.running or response.success
        return response

    def angle(self, t):
        value = 0.0
        for m in sorted(self.targets, key=lambda m: _seconds(m.header.stamp)):
            if _seconds(m.header.stamp) <= t + 1e-9:
                value = m.position[0]
        return value

    def step(self):
        if not self.running:
            return
        self.t_ns += int(TICK * 1e9)
        clock = Clock()
        clock.clock.sec, clock.clock.nanosec = divmod(self.t_ns, 1_000_000_000)
        state = MuscleState(name=MUSCLES, length=[0.1] * 3, velocity=[0.0] * 3,
                            tension=[98.0665, 49.0, 78.4532], temperature=[25.0] * 3, current=[0.0] * 3)
        state.header.stamp = clock.clock
        truth = JointState(name=['elbow_pitch'], position=[self.angle(self.t_ns * 1e-9)])
        truth.header.stamp = clock.clock
        self.state_pub.publish(state)
        self.truth_pub.publish(truth)
        self.clock_pub.publish(clock)

    def answer(self, state):
        if isinstance(self.out.msg_type(), MuscleStiffness):
            out = MuscleStiffness(name=MUSCLES, stiffness=[0.0, 1.0, 1.0], target_length=[0.1] * 3,
                                  s=[0.01, -0.01, -0.02])
        else:
            out = MuscleTension(name=MUSCLES, tension=[10.0] * 3)
        out.header.stamp = state.header.stamp
        self.out.publish(out)


def main():
    # The real nodes' loop and stop (signals, drain-free flush of the reliable writers, shutdown).
    name = sys.argv[1]
    spin_node(lambda: FakeNode(name), args=sys.argv)


if __name__ == '__main__':
    main()
