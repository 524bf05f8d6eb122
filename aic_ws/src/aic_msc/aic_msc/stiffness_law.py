"""Muscle stiffness control (MSC) of the paper (section 3, "Muscle Stiffness Controller"). No rclpy.

    T_target = T_bias + max(0, K (l - l_target + damping_time dl/dt))     (per muscle)

then limited to [0, max_tension]. With ``damping_time`` 0 it is the paper's law.

Why the damping term (ours, not in the paper's formula): the stiffness law alone is a spring, and the
module's tension follows its target with a lag (the current controller's 15 ms reference shaping, the
tension loop, a tick of delay). A lagging spring feeds energy into the joint: measured on the elbow with
K = k on every muscle (plain MSC), the forearm oscillated by 6-17 deg peak to peak at the flexed rests
(-80, -110 deg; elbow_flex_extend), and JAIC flipped its roles every half period. The bearing's own
damping gives the elbow's stiffness mode (K_joint = k sum G_i^2, 22-36 N m/rad at k = 10 kgf/cm) a
damping ratio of only 0.06-0.07. A muscle spindle reports the stretch velocity as well as the length (the
paper's section 3), and the term is that velocity part: the same K times a time constant, so an inhibited
muscle (K = 0) still holds exactly T_bias. ``DEFAULT_DAMPING_TIME`` (0.05 s) gives the elbow's mode a damping
ratio of 0.55-0.70 over -35..-110 deg (zeta = damping_time * omega / 2, omega = sqrt(K_joint / I) = 22-28
rad/s; docs/jaic_decision.md); on the arm and body, with more inertia per joint, omega and so zeta are lower.

Why the max: a wire can only pull. A muscle longer than its target (l > l_target) is stretched like a spring
of stiffness K and pulls back by K (l - l_target) on top of T_bias. A muscle shorter than its target would
need a push to get longer, which a wire cannot give; instead of asking for a tension below T_bias (or a
negative one) it keeps exactly T_bias, so the wire stays taut and never goes slack (a slack wire loses its
length reading's meaning and snaps when it is taken up again). An inhibited (antagonist) muscle has K = 0
and so holds T_bias whatever its length.

Why the limit: the load cell saturates at its rated load (55 kgf on Kengoro); above it the tension feedback
is blind, so targets stay below it (the node's max_target_tension: the driver's limiter, 50 kgf).
"""

import numpy as np

DEFAULT_DAMPING_TIME = 0.05
"""s: the time constant of the velocity term, K damping_time (N s/m) of damping per muscle (module docstring)."""

def target_tensions(length, target_length, stiffness, bias_tension, max_tension, velocity=None,
                    damping_time=DEFAULT_DAMPING_TIME) -> np.ndarray:
    """Target tension (N) of every muscle.

    length, target_length: muscle lengths (m), one entry per muscle. stiffness: K (N/m) per muscle, >= 0.
    bias_tension: T_bias (N), scalar or per muscle. max_tension: upper limit (N), scalar or per muscle.
    velocity: dl/dt (m/s, positive lengthening) per muscle, or None for no velocity term; damping_time (s):
    with 0 or no velocity it is the paper's law. Returns T_bias + max(0, K (l - l_target + damping_time dl/dt)),
    limited to [0, max_tension].
    """
    length = np.asarray(length, dtype=float)
    target_length = np.asarray(target_length, dtype=float)
    stiffness = np.asarray(stiffness, dtype=float)
    stretch = length - target_length
    if damping_time and velocity is not None:
        stretch = stretch + damping_time * np.asarray(velocity, dtype=float)
    stretch_tension = np.maximum(0.0, stiffness * stretch)
    return np.clip(bias_tension + stretch_tension, 0.0, max_tension)


def bias_tensions(n: int, bias_tension, max_tension) -> np.ndarray:
    """The safe fallback: every muscle at T_bias (N), as if all were inhibited (K = 0)."""
    return np.clip(np.broadcast_to(np.asarray(bias_tension, dtype=float), (n,)).copy(), 0.0, max_tension)
