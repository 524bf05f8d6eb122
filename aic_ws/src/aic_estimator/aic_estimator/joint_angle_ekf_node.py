"""Node joint_angle_ekf: /muscle_states -> /estimated_joint_states, one estimate per tick.

Thin wrapper of aic_estimator.ekf.GroupedJointAngleEKF (one filter per muscle group). The estimate of tick
k carries the stamp of the /muscle_states of tick k; the filter's time step is the difference of
consecutive stamps (sim time).
The filter has a single input, so ``lockstep`` only chooses the subscription's QoS: queued and reliable in
lockstep, newest-only in real time (aic_common.node.qos).

Bad input (docs/architecture.md, "Bad input"): a /muscle_states message with the wrong muscles, mismatched
arrays, NaN/inf, a value outside its documented range or a stamp older than the newest accepted is dropped
before it reaches the filter, logged (throttled) and counted in ``rejects``. The same stamp again is a
lockstep re-send and gets the cached estimate.

The muscle model: ``polynomial_file`` at start, then the learner's decisions on /muscle_model
(aic_common.node.model_updates; ``model_update_period``), swapped between two ticks. A learned model also says
how far each wire stretches per newton (``stretch_compliance``): the measured lengths get that stretch
added back, l + kappa (T - T_bias), before the filter compares them with the polynomials. In lockstep a tick
at a decision slot waits (held, in stamp order) until the slot's decision is in.
"""

import numpy as np
from sensor_msgs.msg import JointState

from aic_common.checks.validation import check_muscle_states
from aic_common.node.declaration import declare_parameters
from aic_common.node.parameters import ParameterSpec
from aic_common.node.robot_node import MODEL_UPDATE_PERIOD, POLYNOMIAL_FILE, TickNode, tick_node_parameters
from aic_common.node.spin import spin_node
from aic_common.stamps import stamp_to_ns
from aic_interfaces.msg import MuscleState

from .ekf import NODE_NOISE, GroupedJointAngleEKF

LOCKSTEP_EFFECT = 'chooses the input QoS'
"""What ``lockstep`` changes in this node (its description)."""
PARAMETERS = (
    ParameterSpec('length_noise', NODE_NOISE['length_noise'],
                  'muscle length measurement noise std (m): encoder and model error', unit='m',
                  lower=1e-7, upper=1.0, read_only=True),
    ParameterSpec('velocity_noise', NODE_NOISE['velocity_noise'],
                  'muscle velocity measurement noise std (m/s)', unit='m/s', lower=1e-6, upper=10.0, read_only=True),
    ParameterSpec('acceleration_noise', NODE_NOISE['acceleration_noise'],
                  'white joint acceleration noise std of the process model (rad/s^2)', unit='rad/s^2',
                  lower=1e-3, upper=1e5, read_only=True),
    ParameterSpec('initial_angle_std', NODE_NOISE['initial_angle_std'],
                  'start uncertainty of the angles (rad); the robot starts at the '
                  'calibration posture', unit='rad', lower=1e-4, upper=10.0, read_only=True),
    ParameterSpec('initial_velocity_std', NODE_NOISE['initial_velocity_std'],
                  'start uncertainty of the velocities (rad/s)', unit='rad/s', lower=1e-4, upper=100.0,
                  read_only=True),
)
"""The parameters this node declares itself, in order (aic_common.node.parameters)."""
SHARED_PARAMETERS = tick_node_parameters(LOCKSTEP_EFFECT) + (POLYNOMIAL_FILE, MODEL_UPDATE_PERIOD)
"""Those its base classes and their helpers declare for it."""


class JointAngleEkfNode(TickNode):

    def __init__(self, **node_options):
        super().__init__('joint_angle_ekf', LOCKSTEP_EFFECT, **node_options)
        parameters = declare_parameters(self, PARAMETERS)
        length_noise, velocity_noise = parameters.length_noise, parameters.velocity_noise
        acceleration_noise = parameters.acceleration_noise
        initial_angle_std, initial_velocity_std = parameters.initial_angle_std, parameters.initial_velocity_std
        polynomial = self.muscle_polynomial()
        self.polynomial = polynomial
        self.bias_tension = self.description.module.bias_tension
        self.compliance = polynomial.stretch_compliance()
        self.held = {}
        """Lockstep: stamp_ns -> /muscle_states of ticks waiting for the learner's decision."""
        self.models = self.model_updates(polynomial, self.process_held)
        self.ekf = GroupedJointAngleEKF(
            polynomial, self.description.joint_lower, self.description.joint_upper,
            self.description.calibration_vector(), self.description.muscle_groups(), length_noise=length_noise,
            velocity_noise=velocity_noise, acceleration_noise=acceleration_noise,
            initial_angle_std=initial_angle_std, initial_velocity_std=initial_velocity_std)
        self.tick_output(JointState, '/estimated_joint_states', filled_fields=('position', 'velocity'))
        self.tick_input(MuscleState, '/muscle_states', self.on_muscle_states)
        self.get_logger().info(f'joint_angle_ekf for {self.robot_model}: {len(self.joint_names)} joints from '
                               f'{len(self.muscle_names)} muscles in {len(self.ekf.filters)} groups, '
                               f'polynomial {self.polynomial_file or "fitted at start-up"}')

    def on_muscle_states(self, msg: MuscleState) -> None:
        if not self.admit_input('/muscle_states', msg, check_muscle_states(msg, self.muscle_names, self.limits)):
            return
        stamp_ns = stamp_to_ns(msg.header.stamp)
        if not self.admit_tick(stamp_ns):
            return
        if self.held or self.models.blocks(stamp_ns):
            self.held[stamp_ns] = msg
            return
        self.update(msg, stamp_ns)

    def process_held(self) -> None:
        """Run the held ticks, in stamp order, up to one the learner's decision still blocks."""
        for stamp_ns in sorted(self.held):
            if self.models.blocks(stamp_ns):
                return
            self.update(self.held.pop(stamp_ns), stamp_ns)

    def diagnostic_counters(self) -> dict:
        return {'model_version': self.models.version, 'model_swaps': self.models.swaps}

    def update(self, msg: MuscleState, stamp_ns: int) -> None:
        model = self.models.model_at(stamp_ns)
        if model is not self.polynomial:
            self.ekf.set_polynomial(model)
            self.polynomial, self.compliance = model, model.stretch_compliance()
        lengths = np.asarray(msg.length)
        if self.compliance.any():
            lengths = lengths + self.compliance * (np.asarray(msg.tension) - self.bias_tension)
        angles, velocities = self.ekf.step(stamp_ns, lengths, np.asarray(msg.velocity))
        self.output.position[:] = angles
        self.output.velocity[:] = velocities
        self.publish_tick(stamp_ns)


def main(args=None):
    spin_node(JointAngleEkfNode, args)


if __name__ == '__main__':
    main()
