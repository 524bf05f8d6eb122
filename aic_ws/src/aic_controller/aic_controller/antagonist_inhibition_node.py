"""Node antagonist_inhibition: the AIC decision per tick.

Inputs: /estimated_joint_states (primary, one update per stamp), /muscle_states (MAIC, whose s needs the
lengths l, and jaic_ls and jaic_ff, whose load sharing needs the lengths and temperatures: secondary, paired by stamp in
lockstep; the other modes do not subscribe), /target_posture
(latched commands). Output: /muscle_stiffness (K, target length, s per muscle) with the stamp of the tick.

Each valid target is sent (asynchronously; callbacks never block) to /geometric_model/get_muscle_targets
for the target muscle lengths of the exact geometric model. Determinism rule: a tick whose stamp is >= the
(non-zero) stamp of a received target whose answer is not in yet is buffered, and buffered ticks are
processed in stamp order once the answer arrives. Zero-stamped targets apply from the first tick after their
answer. Before the first target K = 0 (every muscle at T_bias), s = 0, and target_length is the geometric
model's length at the calibration posture.

Bad input (docs/architecture.md, "Bad input"): estimates must name the description's joints in order with
finite angles inside the joint range widened by ``JOINT_RANGE_MARGIN``; /muscle_states must pass
``check_muscle_states`` with the module's limits; on both a stamp older than the newest accepted is refused
(the same stamp again is a lockstep re-send). Targets are validated by ``TargetSchedule.receive`` and service
answers by ``check_muscle_targets_answer``. A refused input is dropped before it is paired or scheduled,
logged (throttled) and counted in ``rejects``.

The muscle model: ``polynomial_file`` at start, then the learner's decisions on /muscle_model
(aic_common.node.model_updates; ``model_update_period``), swapped between two ticks (in lockstep a tick at a
decision slot waits for the slot's decision, as for a target's answer). The Jacobian at the estimate comes
from the model in force; so do the target lengths once that model is a learned one (the service answers the
geometric model): the MSC gets them in /muscle_stiffness, so the swap reaches it with this node's output of
the same tick. ``target_lengths:=geometric_model`` keeps the service's target lengths with a learned model
in force (a learning run's exploration).
"""

import time

import numpy as np
from sensor_msgs.msg import JointState

from aic_common.checks.validation import (
    check_interval,
    check_joint_states,
    check_muscle_states,
    check_muscle_targets_answer,
    check_stamp,
)
from aic_common.constants import MUSCLE_LENGTH_UNCERTAINTY, PAPER_STIFFNESS
from aic_common.node.declaration import declare_parameters
from aic_common.node.parameters import ParameterSpec
from aic_common.node.qos import create_command_subscription
from aic_common.node.robot_node import MODEL_UPDATE_PERIOD, POLYNOMIAL_FILE, TickNode, tick_node_parameters
from aic_common.node.spin import spin_node
from aic_common.stamps import stamp_to_ns
from aic_common.wire.sync import StampPairing
from aic_interfaces.msg import MuscleState, MuscleStiffness
from aic_interfaces.srv import GetMuscleTargets
from kengoro_description import GeometricModel

from .geometric_model_server_node import SERVICE
from .inhibition import MODES, AntagonistInhibition
from .load_sharing import holding_feed_forward, module_capacity, shared_target_lengths
from .targets import TargetSchedule

REQUEST_RETRY = 1.0
"""Wall time (s) after which an unanswered service request is sent again."""

TARGET_LENGTH_SOURCES = ('model_in_force', 'geometric_model')
"""Values of the ``target_lengths`` parameter."""

LOCKSTEP_EFFECT = 'pair /muscle_states by equal stamp instead of the newest'
"""What ``lockstep`` changes in this node (its description)."""
PARAMETERS = (
    ParameterSpec('mode', 'jaic', "jaic: joint-based AIC (the paper's rule), jaic_intent: JAIC with "
                  "the intended direction inside the estimate's uncertainty, jaic_load: JAIC with the direction "
                  "from the joint torque the move needs, gravity included, jaic_ls: JAIC with the load shared "
                  "among the agonists (docs/load_sharing.md), jaic_ff: jaic_ls with the model's holding torque fed "
                  "forward (docs/load_sharing.md), jaic_predict: JAIC on the error predicted t_k / 2 "
                  "ahead (docs/jaic_decision.md), maic: muscle-based AIC, "
                  'msc: plain muscle stiffness control (k for every muscle)', read_only=True, choices=MODES),
    ParameterSpec('stiffness', PAPER_STIFFNESS,
                  "agonist muscle stiffness k (N/m); 9806.65 N/m = 10 kgf/cm, our unit for the "
                  "paper's k = 10", unit='N/m', lower=0.0, upper=1e7, read_only=True),
    ParameterSpec('threshold', 0.0, 'antagonist threshold C: K = k if s < C (unit of s: m/rad '
                  'for jaic/msc, m for maic)', unit='m/rad (m for maic)', lower=-1.0, upper=1.0, read_only=True),
    ParameterSpec('ramp_time', 1.0, 'time t_k (s) of the linear K ramp 0 -> k and k -> 0', unit='s',
                  lower=0.0, upper=60.0, read_only=True),
    ParameterSpec('length_uncertainty', MUSCLE_LENGTH_UNCERTAINTY,
                  'jaic_intent: an error theta_target - theta that changes no muscle length by more than this (m) is '
                  "inside the estimate's uncertainty, and the target's last change gives the direction",
                  unit='m', lower=0.0, upper=0.1, read_only=True),
    ParameterSpec('target_lengths', 'model_in_force',
                  "where the target muscle lengths come from: model_in_force (the learned model once one is in force, "
                  "else the geometric model service), geometric_model (the service's answer always; the Jacobian still "
                  "comes from the model in force). A learning run takes geometric_model: its targets lie where the "
                  'learned model has no data yet, and there its extrapolation held the girdle back (docs/learning.md, '
                  '"The learning run\'s targets")', read_only=True, choices=TARGET_LENGTH_SOURCES),
)
"""The parameters this node declares itself, in order (aic_common.node.parameters)."""
SHARED_PARAMETERS = tick_node_parameters(LOCKSTEP_EFFECT) + (POLYNOMIAL_FILE, MODEL_UPDATE_PERIOD)
"""Those its base classes and their helpers declare for it."""


class AntagonistInhibitionNode(TickNode):

    def __init__(self, **node_options):
        super().__init__('antagonist_inhibition', LOCKSTEP_EFFECT, **node_options)
        parameters = declare_parameters(self, PARAMETERS)
        mode, stiffness, threshold = parameters.mode, parameters.stiffness, parameters.threshold
        ramp_time, length_uncertainty = parameters.ramp_time, parameters.length_uncertainty
        target_lengths = parameters.target_lengths
        self.targets_from_model = target_lengths == 'model_in_force'
        self.polynomial = self.muscle_polynomial()
        self.models = self.model_updates(self.polynomial, self.process_ticks)
        self._learned_targets = (None, None, None)   # (model, target, its lengths): the last evaluated
        geometric_model = GeometricModel(self.description)
        self.calibration_lengths = geometric_model.muscle_lengths(self.description.calibration_vector())
        # The model's statics at the estimated posture (the description's link masses), once a tick for the
        # modes that read them: jaic_load's direction, jaic_ff's feed-forward through the load sharing.
        self.statics = geometric_model.holding_torque if mode in ('jaic_load', 'jaic_ff') else None
        self.feeds_forward = mode == 'jaic_ff'
        self.inhibition = AntagonistInhibition(len(self.muscle_names), mode, stiffness, threshold, ramp_time,
                                               length_uncertainty, self.description.muscle_groups())
        self.load_sharing = mode in ('jaic_ls', 'jaic_ff')
        # jaic_predict decides on the estimate's velocity too: a non-finite one is refused like a position.
        self.estimate_fields = ('position', 'velocity') if mode == 'jaic_predict' else ('position',)
        self.stiffness = stiffness
        self.groups = self.description.muscle_groups()
        self.schedule = TargetSchedule(self.description)
        self.pairing = StampPairing(exact=self.lockstep)
        self.ticks = {}  # stamp_ns -> (estimate, muscle_states), paired and waiting to be processed
        self.unsent = []  # targets waiting for their service answer, oldest first
        self.in_flight = None  # the target whose request is out
        self.in_flight_since = 0.0

        self.client = self.create_client(GetMuscleTargets, SERVICE)
        self.tick_output(MuscleStiffness, '/muscle_stiffness')
        create_command_subscription(self, JointState, '/target_posture', self.on_target)
        self.tick_input(JointState, '/estimated_joint_states', self.on_estimate,
                        filled_fields=('position', 'velocity'))
        # Only MAIC's s and the sharing of jaic_ls and jaic_ff read the muscle states; the other modes do not take
        # /muscle_states at all (one 116-wide message a tick fewer to convert).
        self.uses_lengths = mode in ('maic', 'jaic_ls', 'jaic_ff')
        if self.uses_lengths:
            self.tick_input(MuscleState, '/muscle_states', self.on_muscle_states)
        # Wall-clock retry of requests sent before the server was up or lost: only latency depends on it.
        self.create_timer(0.2, self.send_unsent)
        self.get_logger().info(f'antagonist_inhibition ({mode}) for {self.robot_model}: k={stiffness} N/m, '
                               f'C={threshold}, t_k={ramp_time} s, lockstep={self.lockstep}')

    def diagnostic_counters(self) -> dict:
        return {'mode': self.inhibition.mode, 'model_version': self.models.version}

    def learned_target(self, target) -> np.ndarray:
        """The target's muscle lengths (m) by the learned model in force, evaluated once per model and target.
        A muscle whose length the MSC would refuse, outside (0, max_length] (a learned polynomial far from its
        data), gets the geometric model's length there instead (the service's answer), and the refusal is
        counted: a message the MSC refuses would leave its tick unanswered (seen in a trial that shifted the
        targets, docs/notebook.md, "From docs/learning.md": the lockstep graph stopped)."""
        model, known, lengths = self._learned_targets
        if model is not self.polynomial or known is not target:
            lengths = self.polynomial.lengths(target.posture)
            outside = ~((lengths > 0.0) & (lengths <= self.limits.max_length))   # NaN is outside too
            if outside.any():
                error = check_interval(self.muscle_names, lengths, 0.0, self.limits.max_length, 'target_length',
                                       'm', lower_open=True)
                self.rejects.reject('learned lengths', f'{error} at {np.round(target.posture, 4).tolist()} rad; '
                                                       "the geometric model's length there used instead")
                lengths = np.where(outside, target.data, lengths)
            self._learned_targets = (self.polynomial, target, lengths)
        return lengths

    # --- callbacks: validate and store ------------------------------------------------------------
    def on_target(self, msg: JointState) -> None:
        target, error = None, check_stamp(msg.header.stamp)
        if error is None:
            target, error = self.schedule.receive(msg.name, msg.position, stamp_to_ns(msg.header.stamp),
                                                  ready=False)
        if error:
            self.rejects.reject('/target_posture', error)
            return
        self.unsent.append(target)
        self.send_unsent()

    def send_unsent(self) -> None:
        """Ask the service for the oldest unanswered target. One request is in flight at a time: the
        service's request queue is shallow, and an experiment publishes hundreds of targets at once. A
        request unanswered for ``REQUEST_RETRY`` s of wall time (lost during discovery) is sent again; the
        answer is the same either way."""
        if not self.unsent or not self.client.service_is_ready():
            return
        now = time.monotonic()
        if self.in_flight is not None and now - self.in_flight_since < REQUEST_RETRY:
            return
        target = self.unsent[0]
        request = GetMuscleTargets.Request()
        request.joint_name = list(self.joint_names)
        request.joint_position = target.posture.tolist()
        future = self.client.call_async(request)
        future.add_done_callback(lambda f, t=target: self.on_answer(t, f))
        self.in_flight, self.in_flight_since = target, now

    def on_answer(self, target, future) -> None:
        if not self.unsent or self.unsent[0] is not target:
            return  # the answer to a retried request that was already answered
        self.unsent.pop(0)
        self.in_flight = None
        response = future.result()
        error = 'no answer' if response is None else check_muscle_targets_answer(
            response, self.muscle_names, self.limits.max_length)
        if error:
            self.schedule.drop(target)
            self.rejects.reject('/target_posture', f'no usable answer of {SERVICE} for target '
                                                   f'{target.posture.tolist()} rad: {error}')
        else:
            target.data = np.asarray(response.target_length, dtype=float)
            target.ready = True
        self.send_unsent()
        self.process_ticks()

    def on_estimate(self, msg: JointState) -> None:
        error = check_joint_states(msg, self.joint_names, self.estimate_fields, lower=self.description.joint_lower,
                                   upper=self.description.joint_upper)
        if not self.admit_input('/estimated_joint_states', msg, error):
            return
        stamp_ns = stamp_to_ns(msg.header.stamp)
        if not self.admit_tick(stamp_ns):
            return
        self.queue(self.pairing.push_primary(stamp_ns, msg) if self.uses_lengths else [(stamp_ns, msg, None)])

    def on_muscle_states(self, msg: MuscleState) -> None:
        if not self.admit_input('/muscle_states', msg, check_muscle_states(msg, self.muscle_names, self.limits)):
            return
        self.queue(self.pairing.push_secondary(stamp_to_ns(msg.header.stamp), msg))

    def queue(self, pairs) -> None:
        for stamp_ns, estimate, muscle_states in pairs:
            self.ticks.setdefault(stamp_ns, (estimate, muscle_states))
        self.process_ticks()

    # --- update step ------------------------------------------------------------------------------
    def process_ticks(self) -> None:
        """Process paired ticks in stamp order; stop at one a pending target answer blocks."""
        for stamp_ns in sorted(self.ticks):
            if self.gate.check(stamp_ns) != 'new':
                del self.ticks[stamp_ns]
                continue
            if self.schedule.blocks(stamp_ns) or self.models.blocks(stamp_ns):
                return
            estimate, muscle_states = self.ticks.pop(stamp_ns)
            self.update(stamp_ns, estimate, muscle_states)

    def update(self, stamp_ns, estimate, muscle_states) -> None:
        dt = 0.0 if self.gate.last_stamp_ns is None else (stamp_ns - self.gate.last_stamp_ns) * 1e-9
        target = self.schedule.activate(stamp_ns)
        self.polynomial = self.models.model_at(stamp_ns)
        if target is None:
            stiffness, s = self.inhibition.no_target()
            target_lengths = self.calibration_lengths
        else:
            theta = np.asarray(estimate.position, dtype=float)
            lengths = None if muscle_states is None else np.asarray(muscle_states.length, dtype=float)
            jacobian = self.polynomial.jacobian(theta)
            holding_torque = None if self.statics is None else self.statics(theta)
            stiffness, s = self.inhibition.update(dt, jacobian, theta, target.posture, lengths, target.data,
                                                  holding_torque, estimate.velocity)
            learned = self.targets_from_model and self.polynomial.learned is not None
            target_lengths = self.learned_target(target) if learned else target.data
            if self.load_sharing:
                module = self.description.module
                capacity = module_capacity(np.asarray(muscle_states.temperature, dtype=float), module)
                feed_forward = holding_feed_forward(jacobian, holding_torque, module.bias_tension) \
                    if self.feeds_forward else None
                target_lengths = shared_target_lengths(jacobian, stiffness, lengths, target_lengths, capacity,
                                                       module.bias_tension, self.stiffness, self.groups,
                                                       feed_forward)
        self.output.stiffness[:] = stiffness
        self.output.target_length[:] = target_lengths
        self.output.s[:] = s
        self.publish_tick(stamp_ns)


def main(args=None):
    spin_node(AntagonistInhibitionNode, args)


if __name__ == '__main__':
    main()
