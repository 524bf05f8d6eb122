"""Node muscle_model_learner: /muscle_states + /vision/joint_states -> /muscle_model (issue 17).

Learns the actual robot's muscle lengths as a function of the joint angles (and of the tension, where the
wires stretch) while the robot moves: aic_estimator.model_learning, started from ``polynomial_file``. Each
vision frame (its stamp is its capture time) is paired with the /muscle_states of the same tick.

Decisions: every ``model_update_period`` s of sim time (slot i at stamp i P), the learner decides, from the
frames captured up to (i - 1) P, the model in force from tick i P on, and publishes it on /muscle_model
(aic_interfaces/MuscleModel, latched: reliable, transient local): a new version with its coefficients, or the
version in force alone. A
slot is decided once a frame captured after (i - 1) P has arrived (frames arrive in capture order, a frame
without markers included) and every earlier frame has its muscle states: the decision depends on the data,
never on when they arrived, so lockstep runs are bit-identical. Camera period plus latency must stay below
P (30 Hz and 50 ms: 83 ms < 100 ms), or the graph in lockstep, waiting at slot i P, never gets the frame
that decides it.

``learned_model_file``: the newest accepted model is written there (MusclePolynomialModel YAML with
``learned``), for ``polynomial_file`` of any later run: at most every SAVE_PERIOD s of wall time, and at the
stop (a SIGKILL loses what was accepted since the last write). Bad input is refused as everywhere
(docs/architecture.md).

The learning layer is off the tick path: every thread of the process runs at LEARNER_POLICY (SCHED_IDLE),
so that on a loaded CPU the control loop comes first and a decision waits instead (in lockstep the graph
waits for it, and the CPU is then free). A ``sched_priority`` given to the learner itself still applies
after that.
"""

import os
import time
from collections import OrderedDict, deque
from pathlib import Path

import numpy as np
import yaml
from sensor_msgs.msg import JointState

from aic_common.checks.validation import MAX_MUSCLE_LENGTH, StampOrder, check_muscle_states, check_stamp
from aic_common.node.declaration import declare_parameters, lockstep_parameter
from aic_common.node.model_updates import MODEL_TOPIC, VISION_TOPIC, fill_model_message
from aic_common.node.parameters import ParameterSpec
from aic_common.node.qos import COMMAND_QOS, control_subscription_qos
from aic_common.node.robot_node import POLYNOMIAL_FILE, ROBOT_NODE_PARAMETERS, RobotNode
from aic_common.node.spin import spin_node
from aic_common.stamps import stamp_to_ns
from aic_common.timing.scheduling import leave_realtime_scheduling
from aic_interfaces.msg import MuscleModel, MuscleState

from .model_learning import HELD_OUT_SAMPLES, MIN_HELD_OUT, MuscleMapLearner

SAVE_PERIOD = 5.0
"""Wall time (s) between writes of the learned model file. Measured (arm, real time at 125 Hz,
``run_bench --learn``): writing the arm's model (85 kB of YAML) costs 111 ms of CPU against 7.4 ms for the
decision itself; written at every accepted decision (10 Hz) it made the learner 5.9 ms of CPU per tick and
the loop missed 14.6 % of its ticks (0.01 % without the learner)."""
LEARNER_POLICY = os.SCHED_IDLE
"""The learner's scheduling policy: it takes only the CPU the control loop leaves. Measured (arm,
``run_bench --learn``, one 60 s run each, after the write throttle and the cached range check): missed
ticks at 125 Hz 0.01 % without the learner, 1.04 % with it at niceness 10, 0.60 % at SCHED_IDLE; at 500 Hz
(the loop saturates both cores) 41.8 %, 67.1 %, 51.2 %."""
STATES_KEPT_S = 2.0
"""s of sim time of /muscle_states kept for pairing (a frame is at most its latency older than the newest)."""
PARAMETERS = (
    lockstep_parameter('chooses the input QoS (queued and reliable in lockstep)'),
    ParameterSpec('model_update_period', 0.1, "s of sim time between decisions (the paper's "
                  'learning layer: 10 Hz); must exceed the camera period plus its latency', unit='s',
                  lower=0.01, upper=60.0, read_only=True),
    ParameterSpec('learned_model_file', '', "where each accepted model is written ('' = "
                  'nowhere)', read_only=True),
    ParameterSpec('held_out_frames', HELD_OUT_SAMPLES, 'newest vision frames kept out of the fit to '
                  'judge each candidate (5 s of a 30 Hz camera)', unit='frames', lower=10, upper=100000,
                  read_only=True),
)
"""The parameters this node declares itself, in order (aic_common.node.parameters); its ``model_update_period``
is its own (the decisions' period), not the followers' (aic_common.node.robot_node.MODEL_UPDATE_PERIOD)."""
SHARED_PARAMETERS = ROBOT_NODE_PARAMETERS + (POLYNOMIAL_FILE,)
"""Those its base class and its helper declare for it."""


class MuscleModelLearnerNode(RobotNode):

    def __init__(self, **node_options):
        super().__init__('muscle_model_learner', **node_options)
        parameters = declare_parameters(self, PARAMETERS)
        self.lockstep = parameters.lockstep
        period = parameters.model_update_period
        self.output_file = parameters.learned_model_file
        held_out = parameters.held_out_frames
        self.period_ns = int(round(period * 1e9))
        start = self.muscle_polynomial()
        rng = np.random.default_rng(0)
        check = rng.uniform(self.description.joint_lower, self.description.joint_upper,
                            size=(256, len(self.joint_names)))
        self.learner = MuscleMapLearner(start, self.description.module.bias_tension, check, MAX_MUSCLE_LENGTH,
                                        held_out_samples=held_out, min_held_out=min(MIN_HELD_OUT, held_out))
        self.model = start
        self.states = OrderedDict()           # stamp_ns -> (lengths, tensions)
        self.newest_state_ns = -1
        self.frames = deque()                 # (capture_ns, observed angles or None, observed mask)
        self.next_slot = 1
        self.vision_order = StampOrder()
        self.update_ms = []
        """CPU time (ms, this thread) of each decision (fit, checks, message)."""
        self.unsaved = None                   # the newest accepted model, not yet written
        self.next_save = time.monotonic()
        self.publisher = self.create_publisher(MuscleModel, MODEL_TOPIC, COMMAND_QOS)
        self.raw_subscription(MuscleState, '/muscle_states', self.on_muscle_states, self.muscle_names,
                              control_subscription_qos(self.lockstep))
        self.create_subscription(JointState, VISION_TOPIC, self.on_vision, control_subscription_qos(self.lockstep))
        self.input_order = StampOrder()
        self.get_logger().info(f'muscle_model_learner for {self.robot_model}: a decision every {period:g} s, '
                               f'from {self.polynomial_file or "the geometric fit"}')

    def diagnostic_counters(self) -> dict:
        return {'model_version': self.learner.version, 'frames': self.learner.frames,
                'update_ms_max': f'{max(self.update_ms, default=0.0):.1f}'}

    # --- inputs -----------------------------------------------------------------------------------
    def on_muscle_states(self, msg) -> None:
        if not self.rejects.admit('/muscle_states', check_muscle_states(msg, self.muscle_names, self.limits),
                                  self.input_order, msg.header.stamp):
            return
        stamp_ns = stamp_to_ns(msg.header.stamp)
        if stamp_ns <= self.newest_state_ns:
            return                            # a lockstep re-send
        self.states[stamp_ns] = (np.array(msg.length, dtype=float), np.array(msg.tension, dtype=float))
        self.newest_state_ns = stamp_ns
        while next(iter(self.states)) < stamp_ns - STATES_KEPT_S * 1e9:
            self.states.popitem(last=False)
        self.process()

    def on_vision(self, msg: JointState) -> None:
        error = check_stamp(msg.header.stamp)
        names = list(msg.name)
        if error is None and (len(set(names)) != len(names) or not set(names) <= set(self.joint_names)):
            error = f'names {names} are not joints of {self.robot_model}'
        if error is None and (len(msg.position) != len(names) or not np.all(np.isfinite(msg.position))):
            error = 'position must have one finite angle per name'
        if not self.rejects.admit(VISION_TOPIC, error, self.vision_order, msg.header.stamp):
            return
        capture_ns = stamp_to_ns(msg.header.stamp)
        angles = np.full(len(self.joint_names), np.nan)
        for name, value in zip(names, msg.position):
            angles[self.joint_names.index(name)] = value
        self.frames.append((capture_ns, angles, np.isfinite(angles)))
        self.process()

    # --- update -----------------------------------------------------------------------------------
    def process(self) -> None:
        """Learn from the frames whose muscle states are in, deciding each slot once its data are complete."""
        while self.frames:
            capture_ns, angles, observed = self.frames[0]
            if capture_ns > (self.next_slot - 1) * self.period_ns:
                self.decide()
                continue
            if capture_ns > self.newest_state_ns:
                return                        # its muscle states are still on their way
            self.frames.popleft()
            state = self.states.get(capture_ns)
            if state is not None and observed.any():
                self.learner.add_frame(angles, observed, *state)

    def decide(self) -> None:
        started = time.thread_time()
        model = self.learner.propose()
        if model is not None:
            self.model = model
        msg = MuscleModel()
        report = self.learner.last_report.get('decision', 'too few frames yet')
        if model is not None or self.next_slot == 1:
            fill_model_message(msg, self.model, self.learner.version, self.next_slot * self.period_ns, report)
        else:
            # The model in force again: its version alone (the arrays went out with it; a late node has them
            # from the latched history).
            msg.header.stamp.sec, msg.header.stamp.nanosec = divmod(self.next_slot * self.period_ns, 10**9)
            msg.version, msg.report = self.learner.version, report
        self.publisher.publish(msg)
        self.update_ms.append((time.thread_time() - started) * 1e3)
        self.diagnostics.tick()
        if model is not None:
            self.get_logger().info(f'slot {self.next_slot}: {msg.report} ({self.learner.frames} frames)',
                                   throttle_duration_sec=5.0)
            self.unsaved = model
        if self.unsaved is not None and time.monotonic() >= self.next_save:
            self.save()
        self.next_slot += 1

    def destroy_node(self):
        self.save()
        return super().destroy_node()

    def save(self) -> None:
        """Write the newest accepted model, if any is unwritten."""
        model, self.unsaved = self.unsaved, None
        self.next_save = time.monotonic() + SAVE_PERIOD
        if not self.output_file or model is None:
            return
        path = Path(self.output_file)
        path.parent.mkdir(parents=True, exist_ok=True)
        data = model.to_dict()
        data['learned'] = {**data['learned'], 'update_ms': [float(v) for v in self.update_ms[-200:]]}
        text = yaml.dump(data, Dumper=yaml.CSafeDumper, sort_keys=False, default_flow_style=None)
        temporary = path.with_suffix('.tmp')
        temporary.write_text(f'# Muscle length polynomials of model {model.model_name!r} learned on the robot '
                             f'(muscle_model_learner, version {self.learner.version}).\n' + text)
        temporary.replace(path)               # a reader never sees half a file


def main(args=None):
    # A learner started by a SCHED_FIFO process would inherit its policy.
    leave_realtime_scheduling(LEARNER_POLICY)
    spin_node(MuscleModelLearnerNode, args)


if __name__ == '__main__':
    main()
