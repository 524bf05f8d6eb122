"""The antagonist inhibition decision of the paper (section 3, eqs. for s and K_stiffness). No rclpy.

Joint-based AIC (JAIC): s = G(theta) (theta_target - theta) / |theta_target - theta| (m/rad): the moment arm
of each muscle in the intended direction; negative = the muscle shortens when moving there (agonist).
Muscle-based AIC (MAIC, section 4): s = l_target - l (m).
Decision: K_target[i] = k if s[i] < C else 0 (an inhibited muscle holds T_bias in muscle stiffness control).
MSC mode (plain muscle stiffness control, the paper's comparison): K_target = k for every muscle; s is still
reported with the joint-based formula, for plots, but does not decide anything.

Deadband (JAIC): when |theta_target - theta| < ``deadband`` (rad) the direction is undefined (0/0) and noise
in the estimate would flip the decision every tick, so the previous s, and with it the previous decision, is
kept. Before any decision s is 0.

Groups: with ``groups`` (RobotDescription.muscle_groups: each arm, each leg, the trunk, the neck of the body)
the direction, its norm and the deadband are taken per group, over the group's joints for the group's
muscles: a leg at its target keeps its decision while an arm moves, and the arm's direction is not diluted
by the legs'. Without groups (or with one) all joints form one direction, as in the paper.

Ramp: each muscle's K moves linearly towards its K_target at the rate k / t_k (N/m per s), so 0 -> k and
k -> 0 both take t_k; dt is the difference of tick stamps (sim time).
"""

import numpy as np

MODES = ('jaic', 'maic', 'msc')


def joint_antagonist_value(jacobian, theta, theta_target, deadband, previous_s):
    """JAIC s (m/rad, muscle order) from G (muscles x joints, m/rad) and angles (rad)."""
    direction = np.asarray(theta_target, dtype=float) - np.asarray(theta, dtype=float)
    norm = np.linalg.norm(direction)
    if norm < deadband or norm == 0.0:
        return np.asarray(previous_s, dtype=float).copy()
    return np.asarray(jacobian, dtype=float) @ (direction / norm)


def muscle_antagonist_value(target_lengths, lengths):
    """MAIC s = l_target - l (m)."""
    return np.asarray(target_lengths, dtype=float) - np.asarray(lengths, dtype=float)


def stiffness_targets(s, k, threshold):
    """K_target = k where s < C (agonist), 0 where s >= C (antagonist, inhibited). N/m."""
    return np.where(np.asarray(s, dtype=float) < threshold, float(k), 0.0)


class StiffnessRamp:
    """Per-muscle linear ramp of K (N/m) towards a target at rate k / t_k; ``ramp_time`` 0 jumps."""

    def __init__(self, n_muscles, k, ramp_time):
        if k < 0 or ramp_time < 0:
            raise ValueError('k and ramp_time must be >= 0')
        self.k = float(k)
        self.ramp_time = float(ramp_time)
        self.stiffness = np.zeros(n_muscles)

    def step(self, target, dt):
        target = np.asarray(target, dtype=float)
        if self.ramp_time == 0.0:
            self.stiffness = target.copy()
        else:
            max_change = self.k / self.ramp_time * max(float(dt), 0.0)
            self.stiffness = self.stiffness + np.clip(target - self.stiffness, -max_change, max_change)
        return self.stiffness.copy()


def grouped_joint_antagonist_value(groups, jacobian, theta, theta_target, deadband, previous_s):
    """JAIC s (m/rad) per group of (joint indices, muscle indices, ``np.ix_(muscles, joints)``): each group's
    muscles from the direction of the group's joints (its own norm and deadband)."""
    jacobian = np.asarray(jacobian, dtype=float)
    theta, theta_target = np.asarray(theta, dtype=float), np.asarray(theta_target, dtype=float)
    s = np.asarray(previous_s, dtype=float).copy()
    for joints, muscles, block in groups:
        s[muscles] = joint_antagonist_value(jacobian[block], theta[joints], theta_target[joints], deadband,
                                            s[muscles])
    return s


class AntagonistInhibition:
    """State of the decision: the ramp and the last s. ``update`` runs one tick with a target;
    ``no_target`` one tick before the first target (K = 0, s = 0). ``groups``: (joint indices, muscle
    indices) per muscle group, None for one group of everything."""

    def __init__(self, n_muscles, mode='jaic', k=9806.65, threshold=0.0, ramp_time=1.0, deadband=1e-3,
                 groups=None):
        if mode not in MODES:
            raise ValueError(f'mode {mode!r} must be one of {MODES}')
        self.mode = mode
        self.k = float(k)
        self.threshold = float(threshold)
        self.deadband = float(deadband)
        self.ramp = StiffnessRamp(n_muscles, k, ramp_time)
        self.s = np.zeros(n_muscles)
        self._joint_s = np.zeros(n_muscles)
        # The Jacobian block of each group is indexed the same way every tick: its index is built once.
        self.groups = [(np.asarray(j), np.asarray(m), np.ix_(np.asarray(m), np.asarray(j)))
                       for j, m in groups if len(m)] if groups else None

    def no_target(self):
        """(K, s) before any target: every muscle at K = 0 (T_bias), s = 0."""
        n = len(self.s)
        return np.zeros(n), np.zeros(n)

    def update(self, dt, jacobian, theta, theta_target, lengths, target_lengths):
        """One tick: dt (s) since the previous tick, G (m/rad) at theta (rad), the target posture (rad),
        measured (MAIC only; None in the other modes will do) and target muscle lengths (m). Returns
        (K N/m, s)."""
        if self.groups:
            self._joint_s = grouped_joint_antagonist_value(self.groups, jacobian, theta, theta_target,
                                                           self.deadband, self._joint_s)
        else:
            self._joint_s = joint_antagonist_value(jacobian, theta, theta_target, self.deadband, self._joint_s)
        if self.mode == 'maic':
            self.s = muscle_antagonist_value(target_lengths, lengths)
        else:
            self.s = self._joint_s
        if self.mode == 'msc':
            target = np.full(len(self.s), self.k)
        else:
            target = stiffness_targets(self.s, self.k, self.threshold)
        return self.ramp.step(target, dt), self.s.copy()
