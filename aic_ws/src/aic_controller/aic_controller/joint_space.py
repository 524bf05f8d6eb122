"""Joint space control (JSC), the baseline of Kawamura et al. 2016 as the AIC paper describes it: a joint
torque from a PD law on the estimated joint state, turned into muscle tensions through the muscle
Jacobian only (no length feedback). No rclpy.

tau = Kp (theta_target - theta) - Kd theta_dot                         (N m)
The joint torque made by wire tensions T (N) is tau = -G^T T, G = dl/dtheta (m/rad): a pulling wire
shortens its muscle. T = T_bias + x with x >= 0 the least-squares solution of -G^T x = tau + G^T T_bias
(the bias tensions' own torque is compensated), with a small Tikhonov term lambda |x|^2 so that the split
among redundant muscles is unique and small (scipy.optimize.nnls on the stacked system), then clipped to
the tension limit.
"""

import numpy as np
from scipy.optimize import nnls


def pd_torque(theta_target, theta, theta_dot, kp, kd):
    """Joint torque (N m) of the PD law; kp in N m/rad, kd in N m s/rad."""
    return kp * (np.asarray(theta_target, dtype=float) - np.asarray(theta, dtype=float)) \
        - kd * np.asarray(theta_dot, dtype=float)


def joint_torque_from_tensions(jacobian, tensions):
    """tau = -G^T T (N m)."""
    return -np.asarray(jacobian, dtype=float).T @ np.asarray(tensions, dtype=float)


def tensions_for_torque(jacobian, torque, bias_tension, max_tension, regularization=1e-8):
    """Muscle tensions (N) >= T_bias whose torque -G^T T is the least-squares closest to ``torque``.

    ``regularization`` lambda (m^2, same unit as G^T G) weighs |x|^2 against the torque residual."""
    jacobian = np.asarray(jacobian, dtype=float)
    n_muscles = jacobian.shape[0]
    bias = np.broadcast_to(np.asarray(bias_tension, dtype=float), (n_muscles,))
    a = -jacobian.T
    b = np.asarray(torque, dtype=float) - a @ bias
    a_reg = np.vstack([a, np.sqrt(regularization) * np.eye(n_muscles)])
    b_reg = np.concatenate([b, np.zeros(n_muscles)])
    increments, _ = nnls(a_reg, b_reg)
    return np.minimum(bias + increments, max_tension)


class JointSpaceController:
    """JSC with fixed gains and tension bounds (N)."""

    def __init__(self, kp, kd, bias_tension, max_tension, regularization=1e-8):
        if max_tension < bias_tension:
            raise ValueError('max_tension must be >= bias_tension')
        self.kp, self.kd = float(kp), float(kd)
        self.bias_tension = float(bias_tension)
        self.max_tension = float(max_tension)
        self.regularization = float(regularization)

    def tensions(self, jacobian, theta_target, theta, theta_dot):
        """Muscle tension targets (N, muscle order) for the estimated state (rad, rad/s)."""
        torque = pd_torque(theta_target, theta, theta_dot, self.kp, self.kd)
        return tensions_for_torque(jacobian, torque, self.bias_tension, self.max_tension, self.regularization)

    def idle(self, n_muscles):
        """Tensions before any target: T_bias everywhere."""
        return np.full(n_muscles, self.bias_tension)
