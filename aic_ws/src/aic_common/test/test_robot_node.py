"""TickNode, the base a user's own controller node derives from: a minimal controller (T_bias for every
muscle, one answer per /muscle_states tick) gets the description, the input checks, the stamp order, the
once-per-tick answer and /diagnostics from the base alone."""

import pytest
import rclpy
from aic_common.robot_node import ROBOT_MODEL_DEFAULT, TickNode
from aic_common.sync import ns_to_stamp, stamp_to_ns
from aic_common.testing import nodes_alone
from aic_common.validation import check_muscle_states
from aic_interfaces.msg import MuscleState, MuscleTension
from diagnostic_msgs.msg import DiagnosticStatus

from kengoro_description import GeometricModel, load_description


class HoldBias(TickNode):
    """The smallest controller: every muscle at the module's T_bias."""

    def __init__(self):
        super().__init__('hold_bias', 'chooses the input QoS')
        self.updates = 0
        self.tick_output(MuscleTension, '/muscle_tension_targets')
        self.tick_input(MuscleState, '/muscle_states', self.on_states)

    def diagnostic_events(self):
        return {'updates_seen': self.updates}

    def on_states(self, msg):
        if not self.admit_input('/muscle_states', msg, check_muscle_states(msg, self.muscle_names, self.limits)):
            return
        stamp_ns = stamp_to_ns(msg.header.stamp)
        if self.admit_tick(stamp_ns):
            self.update(stamp_ns, msg)

    def update(self, stamp_ns, msg):
        self.updates += 1
        out = MuscleTension()
        out.header.stamp = msg.header.stamp
        out.name = list(self.muscle_names)
        out.tension = [self.description.module.bias_tension] * len(self.muscle_names)
        self.publish_tick(stamp_ns, out)


def states(description, stamp_ns, tension=20.0):
    msg = MuscleState()
    ns_to_stamp(stamp_ns, msg.header.stamp)
    n = len(description.muscle_names)
    msg.name = list(description.muscle_names)
    msg.length = GeometricModel(description).muscle_lengths(description.calibration_vector()).tolist()
    msg.velocity, msg.temperature, msg.current = [0.0] * n, [25.0] * n, [0.0] * n
    msg.tension = [tension] * n
    return msg


def test_a_tick_node_answers_each_tick_once_and_refuses_bad_and_late_input():
    elbow = load_description('elbow')
    with nodes_alone(HoldBias, args=['--ros-args', '-p', 'lockstep:=true']) as (node,):
        assert node.robot_model == ROBOT_MODEL_DEFAULT == 'elbow'
        assert list(node.muscle_names) == list(elbow.muscle_names)
        assert node.lockstep is True
        assert node.get_parameter('lockstep').value is True
        assert node.describe_parameter('lockstep').read_only

        t1, t2 = 1_000_000_000, 1_002_000_000
        node.on_states(states(elbow, t1))
        assert node.updates == 1 and len(node.published) == 1
        assert node.published[0].tension.tolist() == pytest.approx([2 * 9.80665] * 3)   # the paper's 2 kgf

        node.on_states(states(elbow, t1))          # a lockstep re-send: the same answer, not computed again
        assert node.updates == 1 and len(node.published) == 2
        assert node.published[1] is node.published[0]

        node.on_states(states(elbow, t2, tension=-3.0))    # a wire cannot push
        assert node.rejects.counts['/muscle_states'] == 1
        assert 'tension of' in node.rejects.last_reason['/muscle_states']
        assert node.updates == 1 and len(node.published) == 2

        node.on_states(states(elbow, t2))
        node.on_states(states(elbow, t1))          # older than the newest accepted
        assert node.rejects.counts['/muscle_states'] == 2
        assert node.rejects.last_reason['/muscle_states'].startswith('out-of-order stamp 1000000000 ns')
        assert node.updates == 2 and len(node.published) == 3

        status = node.diagnostics.status()
        values = {item.key: item.value for item in status.values}
        assert status.level == DiagnosticStatus.WARN     # inputs were refused since the last status
        assert values['ticks'] == '2' and values['rejected /muscle_states'] == '2'
        assert values['safety updates_seen'] == '2'
        assert float(values['compute_ms max']) > 0.0


def test_the_robot_model_parameter_chooses_the_description():
    arm = load_description('arm')
    with nodes_alone(HoldBias, args=['--ros-args', '-p', 'robot_model:=arm']) as (node,):
        assert list(node.muscle_names) == list(arm.muscle_names)
        assert list(node.joint_names) == list(arm.joint_names)
        assert node.lockstep is False                  # real time unless set
        node.on_states(states(arm, 5_000_000))
        assert len(node.published[0].tension) == len(arm.muscle_names)
    assert not rclpy.ok()
