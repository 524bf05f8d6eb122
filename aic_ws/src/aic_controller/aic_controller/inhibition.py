"""The antagonist inhibition decision of the paper (section 3, eqs. for s and K_stiffness). No rclpy.

Joint-based AIC (``jaic``, the paper's rule): s = G(theta) (theta_target - theta) / |theta_target - theta|
(m/rad): the moment arm of each muscle in the intended direction; negative = the muscle shortens when moving
there (agonist). The direction is taken from the estimate however small it is; only a literal 0/0 (the
estimate exactly on the target) keeps the previous s.

JAIC with the intended direction (``jaic_intent``, ours, not the paper's): the same s, but where the error
theta_target - theta is too small for the estimate to tell its sign, the direction is that of the target's
last change (the intended motion) instead. "Too small": moving by the error would change no muscle length
by more than the length measurement's uncertainty, |G (theta_target - theta)| <= ``length_uncertainty``
(m; the EKF's length_noise, aic_common.constants.MUSCLE_LENGTH_UNCERTAINTY). Outside that band it is the
paper's rule, reversal on overshoot included. Why it exists: at a rest the literal rule decides on the sign
of an error that is inside the estimate's own uncertainty, so it flips the load-carrying muscles' roles
back and forth (docs/jaic_decision.md).

JAIC with the load (``jaic_load``, ours, not the paper's): the direction is the joint torque the move
needs, gravity included, instead of the angle error: d = tau_hold(theta) + K_joint (theta_target - theta),
where tau_hold (N m) holds the estimated posture still against gravity (GeometricModel.holding_torque, the
model's link masses) and K_joint (N m/rad) = k sum_i G_ij^2 / n_joints, the joint stiffness that muscle
stiffness k on every muscle gives (MSC's), averaged over the group's joints. A muscle pulls its joints the
way that shortens it, so s = G d / |d| < 0 names the muscles that can supply d: the agonists. Without
gravity it is the paper's rule. With gravity, the error outweighs the load where it exceeds tau_hold /
K_joint, the sag that gravity alone gives under MSC: a slow move the way gravity pulls keeps the muscles
that carry the load as agonists, paying out along their target lengths, where the paper's rule inhibits
them and lets the limb fall (docs/jaic_decision.md); a fast one, or one against gravity, is the paper's
rule. Why it exists: issue "the limb that moves with gravity".

JAIC with load sharing (``jaic_ls``, ours, not the paper's): the paper's decision exactly; the node then
shares each group's load among the agonists it left on (load_sharing.py, docs/load_sharing.md).

JAIC with the holding torque fed forward (``jaic_ff``, ours, not the paper's): the decision of ``jaic_intent``
(the paper's rule outside the estimate's uncertainty); the node then gives the agonists, shared as in
``jaic_ls``, the torque that holds the estimated posture still by the model's statics on top of the stiffness
law's (load_sharing.py, docs/load_sharing.md). Why it exists: the paper's law carries a load only by a
stretch, and where the agonists' moment arms are small (the flexed elbow) or the load large (the pull-up)
that stretch is a sag of tens of degrees. Why jaic_intent's decision: without the sag the estimate reaches
and crosses its target at a rest, and the paper's rule reverses the roles at each crossing; at the elbow's
flexion stop it swung the forearm between -110 and -144 deg (docs/load_sharing.md, "The holding torque fed
forward").

JAIC on the predicted error (``jaic_predict``, ours, not the paper's): the paper's s, with the error taken
where it will be when a role change has taken effect: e + t_p de/dt, e = theta_target - theta, de/dt = the
target's rate minus the estimate's velocity, t_p = t_k / 2 (a linear ramp started now has brought half of its
change after t_k / 2). A still joint at a still target gets the paper's rule. Why it exists: where gravity
makes a joint unstable (the raised arm in shoulder flexion: gravity -8.6 N m/rad, the muscles the rule
leaves on +7.0 N m/rad), a rule that switches on the angle alone closes a relay with an integrator (the
ramp) around an unstable joint, which cannot rest: arm_raise's top swung 40-53 deg peak to peak, with the
estimate or with the true angles (docs/jaic_decision.md, "The raised arm at rest"). The rate term is the
phase lead that lets the switching stop there.

Muscle-based AIC (MAIC, section 4): s = l_target - l (m).
Decision: K_target[i] = k if s[i] < C else 0 (an inhibited muscle holds T_bias in muscle stiffness control).
MSC mode (plain muscle stiffness control, the paper's comparison): K_target = k for every muscle; s is still
reported with the joint-based formula, for plots, but does not decide anything.

Groups: with ``groups`` (RobotDescription.muscle_groups: each arm, each leg, the trunk, the neck of the body)
the direction, its norm, the band and the target's last change are taken per group, over the group's
joints for the group's muscles: a leg at its target keeps its decision while an arm moves, and the arm's
direction is not diluted by the legs'. Without groups all joints form one group, as in the paper.

Ramp: each muscle's K moves linearly towards its K_target at the rate k / t_k (N/m per s), so 0 -> k and
k -> 0 both take t_k; dt is the difference of tick stamps (sim time).
"""

import numpy as np

from aic_common.constants import MUSCLE_LENGTH_UNCERTAINTY, PAPER_STIFFNESS

MODES = ('jaic', 'jaic_intent', 'jaic_load', 'jaic_ls', 'jaic_ff', 'jaic_predict', 'maic', 'msc')


def joint_antagonist_value(jacobian, direction, previous_s):
    """s = G d / |d| (m/rad, muscle order) from G (muscles x joints, m/rad) and a direction d (rad); the
    previous s where d = 0 (the 0/0 of the paper's formula)."""
    direction = np.asarray(direction, dtype=float)
    norm = np.linalg.norm(direction)
    if norm == 0.0:
        return np.asarray(previous_s, dtype=float).copy()
    return np.asarray(jacobian, dtype=float) @ (direction / norm)


def intended_direction(jacobian, error, target_change, length_uncertainty):
    """jaic_intent's direction (rad): ``error`` (theta_target - theta) where moving by it changes some
    muscle's length by more than ``length_uncertainty`` (m), else ``target_change`` (the target's last
    change, rad; zeros before any change)."""
    if np.max(np.abs(np.asarray(jacobian, dtype=float) @ error), initial=0.0) > length_uncertainty:
        return error
    return target_change


def load_direction(jacobian, error, holding_torque, k):
    """jaic_load's direction (N m): the holding torque (N m) plus the joint stiffness that muscle stiffness
    ``k`` (N/m) on every muscle of ``jacobian`` (m/rad) gives, averaged over its joints, times ``error``
    (theta_target - theta, rad)."""
    jacobian = np.asarray(jacobian, dtype=float)
    joint_stiffness = float(k) * np.sum(jacobian ** 2) / max(jacobian.shape[1], 1)
    return np.asarray(holding_torque, dtype=float) + joint_stiffness * np.asarray(error, dtype=float)


def muscle_antagonist_value(target_lengths, lengths):
    """MAIC s = l_target - l (m)."""
    return np.asarray(target_lengths, dtype=float) - np.asarray(lengths, dtype=float)


def stiffness_targets(s, k, threshold):
    """K_target = k where s < C (agonist), 0 where s >= C (antagonist, inhibited). N/m."""
    return np.where(np.asarray(s, dtype=float) < threshold, float(k), 0.0)


class TargetRate:
    """The target posture's rate (rad/s, joint order) from the targets in force tick by tick: each change
    divided by the time since the change before it (a stream of targets, e.g. run_experiment's 20 Hz
    interpolation), and 0 once the target has stayed unchanged for longer than that interval (the stream
    ended) or before any change (a single target posture: a step has no rate)."""

    def __init__(self):
        self._last = None
        self._since = 0.0
        self._interval = 0.0
        self.rate = None

    def update(self, theta_target, dt):
        theta_target = np.asarray(theta_target, dtype=float)
        if self._last is None:
            self._last = theta_target.copy()
            self.rate = np.zeros_like(theta_target)
            return self.rate
        self._since += max(float(dt), 0.0)
        if np.any(theta_target != self._last):
            # A change within the same stamp (dt 0) has no rate to give.
            self.rate = ((theta_target - self._last) / self._since if self._since > 0.0
                         else np.zeros_like(theta_target))
            self._interval, self._since = self._since, 0.0
            self._last = theta_target.copy()
        elif self._since > self._interval:
            self.rate = np.zeros_like(theta_target)
        return self.rate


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


class AntagonistInhibition:
    """State of the decision: the ramp, the last s and, per group, the target's last change. ``update``
    runs one tick with a target; ``no_target`` one tick before the first target (K = 0, s = 0).
    ``groups``: (joint indices, muscle indices) per muscle group, None for one group of everything."""

    def __init__(self, n_muscles, mode='jaic', k=PAPER_STIFFNESS, threshold=0.0, ramp_time=1.0,
                 length_uncertainty=MUSCLE_LENGTH_UNCERTAINTY, groups=None):
        if mode not in MODES:
            raise ValueError(f'mode {mode!r} must be one of {MODES}')
        if not length_uncertainty >= 0.0:
            raise ValueError('length_uncertainty must be >= 0 m')
        self.mode = mode
        self.k = float(k)
        self.threshold = float(threshold)
        self.length_uncertainty = float(length_uncertainty)
        self.ramp = StiffnessRamp(n_muscles, k, ramp_time)
        self.s = np.zeros(n_muscles)
        self._joint_s = np.zeros(n_muscles)
        self._groups = groups
        self._blocks = None  # built at the first update, when the number of joints is known
        self._last_target = None
        self._target_change = None
        self.prediction_time = 0.5 * float(ramp_time)
        """s: jaic_predict's t_p (module docstring)."""
        self._target_rate = TargetRate()

    def _group_blocks(self, n_joints):
        groups = self._groups or [(range(n_joints), range(len(self.s)))]
        # The Jacobian block of each group is indexed the same way every tick: its index is built once.
        return [(np.asarray(j), np.asarray(m), np.ix_(np.asarray(m), np.asarray(j)))
                for j, m in groups if len(m)]

    def no_target(self):
        """(K, s) before any target: every muscle at K = 0 (T_bias), s = 0."""
        n = len(self.s)
        return np.zeros(n), np.zeros(n)

    def _track_target(self, theta_target):
        """Remember, per group, the last change of the target posture (rad); only jaic_intent reads it."""
        if self._last_target is None:
            self._target_change = np.zeros(len(theta_target))
        else:
            change = theta_target - self._last_target
            for joints, _, _ in self._blocks:
                if np.any(change[joints] != 0.0):
                    self._target_change[joints] = change[joints]
        self._last_target = theta_target.copy()

    def joint_s(self, jacobian, theta, theta_target, holding_torque=None, velocity=None, dt=0.0):
        """s (m/rad) of the joint modes, per group; updates the remembered target change. ``holding_torque``
        (N m at theta, joint order) is needed by jaic_load only, ``velocity`` (rad/s, the estimate's) and
        ``dt`` (s since the previous tick, for the target's rate) by jaic_predict only."""
        theta, theta_target = np.asarray(theta, dtype=float), np.asarray(theta_target, dtype=float)
        jacobian = np.asarray(jacobian, dtype=float)
        if self._blocks is None:
            self._blocks = self._group_blocks(len(theta))
        intent = self.mode in ('jaic_intent', 'jaic_ff')
        load = self.mode == 'jaic_load'
        if load:
            if holding_torque is None:
                raise ValueError('jaic_load needs the holding torque')
            holding_torque = np.asarray(holding_torque, dtype=float)
        if intent:
            self._track_target(theta_target)
        error = theta_target - theta
        if self.mode == 'jaic_predict':
            if velocity is None:
                raise ValueError('jaic_predict needs the joint velocities')
            target_rate = self._target_rate.update(theta_target, dt)
            error = error + self.prediction_time * (target_rate - np.asarray(velocity, dtype=float))
        s = self._joint_s.copy()
        for joints, muscles, block in self._blocks:
            group_jacobian = jacobian[block]
            direction = error[joints]
            if intent:
                direction = intended_direction(group_jacobian, direction, self._target_change[joints],
                                               self.length_uncertainty)
            elif load:
                direction = load_direction(group_jacobian, direction, holding_torque[joints], self.k)
            s[muscles] = joint_antagonist_value(group_jacobian, direction, s[muscles])
        self._joint_s = s
        return s

    def update(self, dt, jacobian, theta, theta_target, lengths, target_lengths, holding_torque=None,
               velocity=None):
        """One tick: dt (s) since the previous tick, G (m/rad) at theta (rad), the target posture (rad),
        measured (MAIC only; None in the other modes will do) and target muscle lengths (m), the holding
        torque at theta (N m; jaic_load only), the joint velocities (rad/s; jaic_predict only). Returns
        (K N/m, s)."""
        joint_s = self.joint_s(jacobian, theta, theta_target, holding_torque, velocity, dt)
        self.s = muscle_antagonist_value(target_lengths, lengths) if self.mode == 'maic' else joint_s
        if self.mode == 'msc':
            target = np.full(len(self.s), self.k)
        else:
            target = stiffness_targets(self.s, self.k, self.threshold)
        return self.ramp.step(target, dt), self.s.copy()
