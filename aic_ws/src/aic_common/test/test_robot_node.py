"""TickNode, the base a user's own controller node derives from: a minimal controller (T_bias for every
muscle, one answer per /muscle_states tick) gets the description, the input checks, the stamp order, the
once-per-tick answer and /diagnostics from the base alone."""

import pytest
import rclpy
from builtin_interfaces.msg import Time
from diagnostic_msgs.msg import DiagnosticStatus
from rclpy.serialization import serialize_message

from aic_common.checks.validation import check_muscle_states
from aic_common.node.robot_node import ROBOT_MODEL_DEFAULT, TickNode
from aic_common.stamps import ns_to_stamp, stamp_to_ns
from aic_common.testing import nodes_alone
from aic_interfaces.msg import MuscleState, MuscleTension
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
        self.output.tension[:] = self.description.module.bias_tension
        self.publish_tick(stamp_ns)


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


def test_a_tick_node_takes_serialized_input_and_refuses_bytes_of_no_message():
    """What DDS delivers: the bytes of a MuscleState. Bytes that are no MuscleState (cut short, another
    type) are refused like any bad input, with the reason."""
    elbow = load_description('elbow')
    with nodes_alone(HoldBias, args=['--ros-args', '-p', 'lockstep:=true']) as (node,):
        (subscription,) = [s for s in node.subscriptions if s.topic_name == '/muscle_states']
        assert subscription.raw
        data = serialize_message(states(elbow, 1_000_000_000))
        subscription.callback(data[:40])
        subscription.callback(serialize_message(Time(sec=1)))
        assert node.rejects.counts['/muscle_states'] == 2
        assert node.rejects.last_reason['/muscle_states'].startswith('not a serialized aic_interfaces/msg/MuscleState')
        assert node.updates == 0
        subscription.callback(data)
        assert node.updates == 1 and list(node.published[0].name) == list(elbow.muscle_names)
        assert node.published[0].header.stamp.sec == 1


def test_the_robot_model_parameter_chooses_the_description():
    arm = load_description('arm')
    with nodes_alone(HoldBias, args=['--ros-args', '-p', 'robot_model:=arm']) as (node,):
        assert list(node.muscle_names) == list(arm.muscle_names)
        assert list(node.joint_names) == list(arm.joint_names)
        assert node.lockstep is False                  # real time unless set
        node.on_states(states(arm, 5_000_000))
        assert len(node.published[0].tension) == len(arm.muscle_names)
    assert not rclpy.ok()


class BusyHoldBias(HoldBias):
    """HoldBias whose update burns ``BUSY_S`` of CPU and whose input callback burns as much again before it."""

    BUSY_S = 0.02

    @staticmethod
    def burn(seconds):
        import time
        end = time.thread_time() + seconds
        while time.thread_time() < end:
            pass

    def on_states(self, msg):
        self.burn(self.BUSY_S)
        super().on_states(msg)

    def update(self, stamp_ns, msg):
        self.burn(self.BUSY_S)
        super().update(stamp_ns, msg)


def test_diagnostics_report_the_cpu_of_the_update_step_and_of_the_whole_input_callback():
    # Driven through the subscription's own callback (the serialized bytes, as DDS delivers them): the
    # callback's CPU holds the update's and the node's own work before it.
    elbow = load_description('elbow')
    with nodes_alone(BusyHoldBias, args=['--ros-args', '-p', 'lockstep:=true']) as (node,):
        [subscription] = [s for s in node.subscriptions if s.topic_name == '/muscle_states']
        for tick in range(3):
            subscription.callback(serialize_message(states(elbow, 1_000_000_000 + tick * 2_000_000)))
        values = {kv.key: float(kv.value) for kv in node.diagnostics.status().values
                  if kv.key in ('update_cpu_s', 'callback_cpu_s', 'ticks')}
    busy = 3 * BusyHoldBias.BUSY_S
    assert values['ticks'] == 3
    assert busy <= values['update_cpu_s'] < busy + 0.03
    assert 2 * busy <= values['callback_cpu_s'] < 2 * busy + 0.03
