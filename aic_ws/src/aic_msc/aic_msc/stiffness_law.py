"""Muscle stiffness control (MSC) of the paper (section 3, "Muscle Stiffness Controller"). No rclpy.

    T_target = T_bias + max(0, K (l - l_target))           (per muscle)

then limited to [0, tension_limit].

Why the max: a wire can only pull. A muscle longer than its target (l > l_target) is stretched like a spring
of stiffness K and pulls back by K (l - l_target) on top of T_bias. A muscle shorter than its target would
need a push to get longer, which a wire cannot give; instead of asking for a tension below T_bias (or a
negative one) it keeps exactly T_bias, so the wire stays taut and never goes slack (a slack wire loses its
length reading's meaning and snaps when it is taken up again). An inhibited (antagonist) muscle has K = 0
and so holds T_bias whatever its length.

Why the limit: the load cell saturates at its rated load (55 kgf on Kengoro); above it the tension feedback
is blind, so targets stay below it (default 50 kgf).
"""

import numpy as np

KGF = 9.80665
"""Newtons per kilogram-force."""

DEFAULT_TENSION_BIAS = 2.0 * KGF
"""T_bias (N): 2 kgf, enough to keep a wire taut."""

DEFAULT_TENSION_LIMIT = 50.0 * KGF
"""Upper limit of the target tension (N): 50 kgf, below the load cell's 55 kgf."""


def target_tensions(length, target_length, stiffness, tension_bias=DEFAULT_TENSION_BIAS,
                    tension_limit=DEFAULT_TENSION_LIMIT) -> np.ndarray:
    """Target tension (N) of every muscle.

    length, target_length: muscle lengths (m), one entry per muscle. stiffness: K (N/m) per muscle, >= 0.
    tension_bias: T_bias (N), scalar or per muscle. tension_limit: upper limit (N), scalar or per muscle.
    Returns T_bias + max(0, K (l - l_target)), limited to [0, tension_limit].
    """
    length = np.asarray(length, dtype=float)
    target_length = np.asarray(target_length, dtype=float)
    stiffness = np.asarray(stiffness, dtype=float)
    stretch_tension = np.maximum(0.0, stiffness * (length - target_length))
    return np.clip(tension_bias + stretch_tension, 0.0, tension_limit)


def bias_tensions(n: int, tension_bias=DEFAULT_TENSION_BIAS, tension_limit=DEFAULT_TENSION_LIMIT) -> np.ndarray:
    """The safe fallback: every muscle at T_bias (N), as if all were inhibited (K = 0)."""
    return np.clip(np.broadcast_to(np.asarray(tension_bias, dtype=float), (n,)).copy(), 0.0, tension_limit)
