"""Node geometric_model_server: service /geometric_model/get_muscle_targets.

Answers the exact geometric model (straight segments, kengoro_description.GeometricModel, not the
polynomial): muscle lengths (m) and the muscle Jacobian dl/dtheta (m/rad) at the requested posture.
Joints not named take the calibration posture. A bad request (unknown or duplicate names, mismatched
lengths, NaN/inf, outside the joint range: ``aic_common.checks.validation.check_posture``) is answered
success=false with the reason, logged (throttled) and counted in ``rejects``; the model is not evaluated.

Who reads what: the antagonist inhibition node takes the target lengths (one request per target; the
service is their one source). No node of the graph reads the Jacobian at the target: the decision needs
G at the *estimate*, every tick, which the AIC evaluates from its muscle polynomials (a service round
trip per tick could not keep 500 Hz). It is in the answer for clients, a planner or a tool that wants the
model's moment arms at a posture without loading the description.
"""

import numpy as np

from aic_common.node.robot_node import ROBOT_NODE_PARAMETERS, RobotNode
from aic_common.node.spin import spin_node
from aic_interfaces.srv import GetMuscleTargets
from kengoro_description import GeometricModel

from .targets import merge_posture

SERVICE = '/geometric_model/get_muscle_targets'
PARAMETERS = ()
"""The parameters this node declares itself (aic_common.node.parameters): none."""
SHARED_PARAMETERS = ROBOT_NODE_PARAMETERS
"""Those its base class declares for it."""


def answer_request(description, geometric, joint_names, joint_positions, response):
    """Fill ``response`` for the request; returns the error string or None. No rclpy needed."""
    posture, error = merge_posture(description, description.calibration_vector(), joint_names,
                                   joint_positions)
    if error:
        response.success = False
        response.message = error
        return error
    response.success = True
    response.message = ''
    response.muscle_name = list(description.muscle_names)
    response.target_length = geometric.muscle_lengths(posture).tolist()
    response.jacobian_joint_name = list(description.joint_names)
    response.jacobian = np.asarray(geometric.muscle_jacobian(posture)).ravel().tolist()
    return None


class GeometricModelServer(RobotNode):

    def __init__(self, **node_options):
        super().__init__('geometric_model_server', **node_options)
        self.geometric = GeometricModel(self.description)
        self.requests = 0
        self.create_service(GetMuscleTargets, SERVICE, self.on_request)
        self.get_logger().info(f'geometric model of {self.robot_model}: {len(self.muscle_names)} muscles')

    def on_request(self, request, response):
        self.requests += 1
        self.diagnostics.tick()
        error = answer_request(self.description, self.geometric, request.joint_name, request.joint_position,
                               response)
        if error:
            self.rejects.reject(SERVICE, error)
        return response


def main(args=None):
    spin_node(GeometricModelServer, args)


if __name__ == '__main__':
    main()
