"""The posture servo: an outer loop that shifts the posture the muscle stiffness law is given, so that the
estimated posture reaches the commanded one. No rclpy. Ours, not the paper's; off by default.

Why it exists: muscle stiffness control holds a load only by stretching the agonists past their target
lengths, T = T_bias + k (l - l_target), so a limb that carries weight settles short of its target: the
sag is (tension the load needs - T_bias) / (k |moment arm|) in joint space, tens of degrees for the
shoulder girdle at the paper's k (docs/learning.md). An experiment that has to *visit* postures, such as the
learning run of issue 17, needs the limb where it was sent; the paper's controllers, and every comparison
of them, run without it.

Law, per joint j, with the commanded target theta_target and the estimate theta (rad), every tick of
dt (s):

    offset_j <- clip(offset_j + rate (theta_target_j - theta_j) dt, -limit, limit)
    offset_j <- clip(offset_j, lower_j - theta_target_j, upper_j - theta_target_j)
    theta_servo = theta_target + offset

``rate`` (1/s) is the integral gain: a sag that the shifted target fully removes (a quasi-static joint) decays
as exp(-rate t). The second clip is the anti-windup: the shifted target stays inside the joint range, and the
offset does not grow past what the range lets it use. ``limit`` (rad) bounds how far the servo may move the
target from the command, and with it the extra stretch it asks of the agonists (k |G| limit).
"""

import numpy as np

POSTURE_SERVO_LIMIT = 0.35
"""rad: the default largest shift per joint. The shift stretches an agonist by up to |G| times it, and the
law turns that into k |G| limit of tension above T_bias: with the arm's largest moment arm (0.135 m/rad, a
girdle muscle on scapula_abduction at the calibration posture) and the paper's k, 0.35 rad asks for
463 N, just inside the module's range above T_bias (490.3 - 19.6 N). So the servo alone never asks a
module for more than it can give."""


class PostureServo:
    """Integral shift of the target posture (rad, joint order) inside [lower, upper] (rad)."""

    def __init__(self, rate, limit, lower, upper):
        if not rate >= 0.0:
            raise ValueError('rate must be >= 0 1/s')
        if not limit >= 0.0:
            raise ValueError('limit must be >= 0 rad')
        self.rate = float(rate)
        self.limit = float(limit)
        self.lower = np.asarray(lower, dtype=float)
        self.upper = np.asarray(upper, dtype=float)
        self.offset = np.zeros(len(self.lower))
        """rad per joint: what the servo adds to the command."""

    @property
    def enabled(self) -> bool:
        return self.rate > 0.0 and self.limit > 0.0

    def step(self, theta_target, theta, dt, usable=None):
        """The shifted target (rad) for this tick, from the command, the estimate (rad) and dt (s) since the
        previous tick. ``usable(posture) -> bool``, when given, may refuse the new shift (the node refuses one
        where the muscle model gives a length its consumers would refuse): the shift then stays as it was,
        clipped to the range around the new command."""
        theta_target = np.asarray(theta_target, dtype=float)
        error = theta_target - np.asarray(theta, dtype=float)
        offset = np.clip(self.offset + self.rate * error * max(float(dt), 0.0), -self.limit, self.limit)
        offset = np.clip(offset, self.lower - theta_target, self.upper - theta_target)
        if usable is not None and not usable(theta_target + offset):
            offset = np.clip(self.offset, self.lower - theta_target, self.upper - theta_target)
        self.offset = offset
        return theta_target + self.offset
