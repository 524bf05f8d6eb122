"""Load sharing among the agonists AIC leaves on (``jaic_ls``; ours, after the paper's section 5 and Asano et
al., Humanoids 2013). No rclpy. The law, its reasons and where it acts: docs/load_sharing.md.

Per muscle group (each arm, each leg, trunk, neck; RobotDescription.muscle_groups), with G the group's block
of the geometric model's muscle Jacobian (m/rad) at the estimated posture:

- The agonists A are the muscles whose K the AIC decision left above 0 (an inhibited muscle, K = 0, is not
  touched: it holds T_bias). x0_i = K_i max(0, l_i - l_target_i) (N) is what the stiffness law would make
  agonist i pull above T_bias, and tau = -G_A^T x0 (N m) the joint torque the agonists give together.
- The shared load x (N above T_bias) gives the same torque, -G_A^T x = tau, each x_i in [0, w_i], and
  minimises sum_i (x_i / w_i)^2: the sum of the squared utilisations. w_i (N) is what muscle i can give
  above T_bias: its module's capacity at its temperature (``module_capacity``) less T_bias, times
  K_i / k (a muscle the AIC is ramping in or out joins the sharing in proportion, so nothing jumps).
  Unbounded: x = W^2 G (G^T W^2 G)^+ G^T x0, W = diag(w): muscles that pull the same way with the same
  moment arms and the same capacity get the same tension; bounds by clamping and solving again for the
  rest (``share``). Equal modules heat with current squared, so the quadratic is also the least Joule heat
  for the torque.
- Acts on the target lengths: l_target'_i = l_i - x_i / K_i, so that the muscle stiffness controller's law
  T_bias + K (l - l_target' + damping_time dl/dt) gives x_i at this tick's lengths and keeps K = k (and its
  damping) around them.

The holding torque fed forward (``jaic_ff``, ours; issue "beyond the paper's pull-up"): the agonists give,
on top of the stiffness law's torque, what holds the estimated posture still: tau_ff = tau_hold(theta) +
G^T T_bias (N m), tau_hold the model's statics (GeometricModel.holding_torque: the description's link masses,
the torque the muscles must supply) less what every muscle's T_bias already gives (-G^T T_bias). So
-G_A^T x = tau + tau_ff, the same sharing and bounds (``shared_target_lengths(..., feed_forward=tau_ff)``).
At the target the law's stretch is zero and the feed-forward alone carries the load, where the paper's law
needs a stretch, hence a sag, to carry it (docs/load_sharing.md, "What the stiffness law gives there").
Where the bounds leave no such x (the load needs more than the agonists can give, or a muscle the decision
inhibited) the group keeps the stiffness law's own target lengths: the plain law, never more than a module
can give.
"""

import numpy as np

SHARE_ITERATIONS = 32
"""Clamp-and-solve rounds of ``share``; each round fixes at least one muscle at a bound, so a group of at most
26 muscles (a leg) is done well within it."""


def module_capacity(temperature, module) -> np.ndarray:
    """Tension (N) each module can give at its temperature (degC): the driver's ``tension_limit``, or less
    once over-temperature derating has lowered the current limit (linearly from ``max_current`` at
    ``derating_start_temperature`` to the safe-hold current at ``derating_end_temperature``, as the
    driver does; the safe-hold current holds T_bias)."""
    temperature = np.asarray(temperature, dtype=float)
    span = module.derating_end_temperature - module.derating_start_temperature
    fraction = np.clip((module.derating_end_temperature - temperature) / span, 0.0, 1.0)
    hold_current = module.bias_tension / module.tension_per_current()
    current_limit = hold_current + fraction * (module.max_current - hold_current)
    return np.minimum(module.tension_limit, current_limit * module.tension_per_current())


def share(moment_arms, load, weights, tolerance=1e-6, extra_torque=None) -> np.ndarray:
    """The shared load x (N, per agonist) for ``moment_arms`` G_A (agonists x joints, m/rad), the agonists'
    own ``load`` x0 (N above T_bias, each >= 0) and ``weights`` w (N, > 0: what each can give above T_bias):
    G_A^T x = G_A^T x0 - extra_torque (``extra_torque``, N m per joint: a torque the agonists are to give on
    top of x0's, -G_A^T x being the joint torque of x; none by default), 0 <= x <= w, least sum (x / w)^2.
    Where the bounds leave no such x (the torque is more than the agonists can give, or needs a push), x0 is
    returned unchanged."""
    G = np.asarray(moment_arms, dtype=float)
    x0 = np.asarray(load, dtype=float)
    w = np.asarray(weights, dtype=float)
    torque = G.T @ x0
    if extra_torque is not None:
        torque = torque - np.asarray(extra_torque, dtype=float)
    x = np.zeros(len(x0))
    free = np.ones(len(x0), dtype=bool)
    for _ in range(SHARE_ITERATIONS):
        rest = torque - G[~free].T @ x[~free]
        Gf, wf = G[free], w[free]
        if not free.any():
            break
        solution = wf ** 2 * (Gf @ (np.linalg.pinv(Gf.T @ (wf[:, None] ** 2 * Gf)) @ rest))
        x[free] = solution
        low, high = free & (x < 0.0), free & (x > w)
        if not (low.any() or high.any()):
            break
        x[low], x[high] = 0.0, w[high]
        free &= ~(low | high)
    scale = max(np.max(np.abs(torque)), 1e-9)
    feasible = (np.all(x >= -tolerance * scale) and np.all(x <= w + tolerance * scale)
                and np.max(np.abs(G.T @ x - torque)) <= tolerance * scale)
    return np.clip(x, 0.0, w) if feasible else x0.copy()


def shared_target_lengths(jacobian, stiffness, lengths, target_lengths, capacity, bias_tension, k,
                          groups=None, feed_forward=None) -> np.ndarray:
    """Target lengths (m, every muscle) with the load shared among each group's agonists.

    jacobian: G (muscles x joints, m/rad) at the estimated posture; stiffness: K (N/m) of this tick, the
    AIC's; lengths, target_lengths: measured and geometric-model target lengths (m); capacity: what each
    module can give (N, ``module_capacity``); bias_tension: T_bias (N); k: the agonists' stiffness (N/m).
    groups: (joint indices, muscle indices) per group, None for one group. feed_forward: tau_ff (N m, every
    joint; ``holding_feed_forward``), the torque the agonists give on top of the law's, or None (jaic_ls).
    Muscles with K = 0 keep their target lengths; so do, without a feed-forward, groups with fewer than two
    agonists and groups whose load is zero, and, with one, groups without an agonist."""
    jacobian = np.asarray(jacobian, dtype=float)
    stiffness = np.asarray(stiffness, dtype=float)
    lengths = np.asarray(lengths, dtype=float)
    result = np.asarray(target_lengths, dtype=float).copy()
    groups = groups or [(range(jacobian.shape[1]), range(len(stiffness)))]
    weights = (np.asarray(capacity, dtype=float) - bias_tension) * stiffness / float(k)
    for joints, muscles in groups:
        muscles = np.asarray(muscles, dtype=int)
        agonists = muscles[(stiffness[muscles] > 0.0) & (weights[muscles] > 0.0)]
        joints = np.asarray(joints, dtype=int)
        load = stiffness[agonists] * np.maximum(0.0, lengths[agonists] - result[agonists])
        if feed_forward is None and (len(agonists) < 2 or not np.any(load > 0.0)):
            continue
        if not len(agonists):
            continue
        extra = None if feed_forward is None else np.asarray(feed_forward, dtype=float)[joints]
        x = share(jacobian[np.ix_(agonists, joints)], load, weights[agonists], extra_torque=extra)
        result[agonists] = lengths[agonists] - x / stiffness[agonists]
    return result


def holding_feed_forward(jacobian, holding_torque, bias_tension) -> np.ndarray:
    """tau_ff (N m, every joint) of ``jaic_ff``: the holding torque ``holding_torque`` (N m, what the muscles
    must supply to hold the posture still: GeometricModel.holding_torque) less what every muscle at T_bias
    already supplies, -G^T T_bias (``jacobian`` G, muscles x joints, m/rad; ``bias_tension`` T_bias, N)."""
    jacobian = np.asarray(jacobian, dtype=float)
    return np.asarray(holding_torque, dtype=float) + jacobian.T @ np.full(jacobian.shape[0], float(bias_tension))
