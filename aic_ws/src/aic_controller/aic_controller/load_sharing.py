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


def share(moment_arms, load, weights, tolerance=1e-6) -> np.ndarray:
    """The shared load x (N, per agonist) for ``moment_arms`` G_A (agonists x joints, m/rad), the agonists'
    own ``load`` x0 (N above T_bias, each >= 0) and ``weights`` w (N, > 0: what each can give above T_bias):
    G_A^T x = G_A^T x0, 0 <= x <= w, least sum (x / w)^2. Where the bounds leave no such x (the torque is
    more than the agonists can give, or needs a push), x0 is returned unchanged."""
    G = np.asarray(moment_arms, dtype=float)
    x0 = np.asarray(load, dtype=float)
    w = np.asarray(weights, dtype=float)
    torque = G.T @ x0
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
                          groups=None) -> np.ndarray:
    """Target lengths (m, every muscle) with the load shared among each group's agonists.

    jacobian: G (muscles x joints, m/rad) at the estimated posture; stiffness: K (N/m) of this tick, the
    AIC's; lengths, target_lengths: measured and geometric-model target lengths (m); capacity: what each
    module can give (N, ``module_capacity``); bias_tension: T_bias (N); k: the agonists' stiffness (N/m).
    groups: (joint indices, muscle indices) per group, None for one group. Muscles with K = 0, groups with
    fewer than two agonists and groups whose load is zero keep their target lengths."""
    jacobian = np.asarray(jacobian, dtype=float)
    stiffness = np.asarray(stiffness, dtype=float)
    lengths = np.asarray(lengths, dtype=float)
    result = np.asarray(target_lengths, dtype=float).copy()
    groups = groups or [(range(jacobian.shape[1]), range(len(stiffness)))]
    weights = (np.asarray(capacity, dtype=float) - bias_tension) * stiffness / float(k)
    for joints, muscles in groups:
        muscles = np.asarray(muscles, dtype=int)
        agonists = muscles[(stiffness[muscles] > 0.0) & (weights[muscles] > 0.0)]
        if len(agonists) < 2:
            continue
        load = stiffness[agonists] * np.maximum(0.0, lengths[agonists] - result[agonists])
        if not np.any(load > 0.0):
            continue
        x = share(jacobian[np.ix_(agonists, np.asarray(joints, dtype=int))], load, weights[agonists])
        result[agonists] = lengths[agonists] - x / stiffness[agonists]
    return result
