"""Node joint_space_controller: the JSC baseline (Kawamura et al. 2016) per tick.

/estimated_joint_states (primary) and /target_posture (latched commands; same validation and stamp rule as
antagonist_inhibition, no service needed) -> /muscle_tension_targets with the stamp of the tick. Before the
first target every muscle gets T_bias (the description's ``module.bias_tension``). JSC uses only the
estimate, so ``lockstep`` has no input to pair; it only chooses the subscription's QoS (aic_common.node.qos).

Bad input (docs/architecture.md, "Bad input"): estimates must name the description's joints in order with
finite angles inside the joint range widened by ``JOINT_RANGE_MARGIN`` and finite velocities, and a stamp not
older than the newest accepted (the same stamp again is a lockstep re-send); targets are validated by
``TargetSchedule.receive``. A refused input is dropped, logged (throttled) and counted in ``rejects``.
"""

import numpy as np
from sensor_msgs.msg import JointState

from aic_common.checks.validation import check_joint_states, check_stamp
from aic_common.node.declaration import declare_parameters
from aic_common.node.parameters import FromDescription, ParameterSpec
from aic_common.node.qos import create_command_subscription
from aic_common.node.robot_node import POLYNOMIAL_FILE, TickNode, tick_node_parameters
from aic_common.node.spin import spin_node
from aic_common.stamps import stamp_to_ns
from aic_interfaces.msg import MuscleTension

from .joint_space import JointSpaceController
from .targets import TargetSchedule

LOCKSTEP_EFFECT = 'chooses the input QoS'
"""What ``lockstep`` changes in this node (its description)."""
PARAMETERS = (
    ParameterSpec('kp', 20.0, 'joint stiffness gain Kp (N m/rad)', unit='N m/rad', lower=0.0, upper=1e4,
                  read_only=True),
    ParameterSpec('kd', 1.0, 'joint damping gain Kd (N m s/rad)', unit='N m s/rad', lower=0.0, upper=1e3,
                  read_only=True),
    # At most the load cell's rated load: the current controller refuses target tensions above it (a target
    # the cell could never report), so a larger limit fails here, at start-up.
    ParameterSpec('max_target_tension', FromDescription('module.tension_limit'), "maximum target tension "
                  "(N); the description's module.tension_limit (the driver's limiter) by "
                  "default", unit='N', lower=0.0, upper=FromDescription('module.load_cell_limit'), read_only=True),
)
"""The parameters this node declares itself, in order (aic_common.node.parameters). T_bias is none of them: the
node reads the description's ``module.bias_tension``."""
SHARED_PARAMETERS = tick_node_parameters(LOCKSTEP_EFFECT) + (POLYNOMIAL_FILE,)
"""Those its base classes and their helpers declare for it."""


class JointSpaceControllerNode(TickNode):

    def __init__(self, **node_options):
        super().__init__('joint_space_controller', LOCKSTEP_EFFECT, **node_options)
        parameters = declare_parameters(self, PARAMETERS)
        kp, kd = parameters.kp, parameters.kd
        self.bias_tension = self.description.module.bias_tension
        """T_bias (N), the minimum wire tension: the description's ``module.bias_tension``."""
        self.polynomial = self.muscle_polynomial()
        self.controller = JointSpaceController(kp, kd, self.bias_tension, parameters.max_target_tension)
        self.schedule = TargetSchedule(self.description)
        self.tick_output(MuscleTension, '/muscle_tension_targets')
        create_command_subscription(self, JointState, '/target_posture', self.on_target)
        self.tick_input(JointState, '/estimated_joint_states', self.on_estimate,
                        filled_fields=('position', 'velocity'))
        self.get_logger().info(f'joint_space_controller for {self.robot_model}: kp={kp} N m/rad, '
                               f'kd={kd} N m s/rad')

    def on_target(self, msg: JointState) -> None:
        error = check_stamp(msg.header.stamp)
        if error is None:
            _, error = self.schedule.receive(msg.name, msg.position, stamp_to_ns(msg.header.stamp))
        if error:
            self.rejects.reject('/target_posture', error)

    def on_estimate(self, msg: JointState) -> None:
        error = check_joint_states(msg, self.joint_names, fields=('position', 'velocity'),
                                   lower=self.description.joint_lower, upper=self.description.joint_upper)
        if not self.admit_input('/estimated_joint_states', msg, error):
            return
        stamp_ns = stamp_to_ns(msg.header.stamp)
        if not self.admit_tick(stamp_ns):
            return
        self.update(stamp_ns, msg)

    def update(self, stamp_ns: int, estimate: JointState) -> None:
        target = self.schedule.activate(stamp_ns)
        if target is None:
            tensions = self.controller.idle(len(self.muscle_names))
        else:
            theta = np.asarray(estimate.position, dtype=float)
            tensions = self.controller.tensions(self.polynomial.jacobian(theta), target.posture, theta,
                                                np.asarray(estimate.velocity, dtype=float))
        self.output.tension[:] = tensions
        self.publish_tick(stamp_ns)


def main(args=None):
    spin_node(JointSpaceControllerNode, args)


if __name__ == '__main__':
    main()
