"""The colour scale of wire tension, shared by the videos, the stills and the live viewer. No rclpy.

One scale for every wire and every robot: from T_bias (the tension every wire keeps, blue) to the load
cell's limit (red, where the reading saturates), both read from the robot's description
(``module.bias_tension``, ``module.load_cell_limit``), piecewise linear in tension between the stops below.
Tensions outside the range take the colour of its end."""

import numpy as np

SCALE_STOPS = ((0.0, (0.15, 0.40, 1.00)), (0.25, (0.00, 0.80, 0.80)), (0.5, (1.00, 0.85, 0.00)),
               (1.0, (1.00, 0.00, 0.00)))
"""(fraction of the way from T_bias to the load cell's limit, RGB in 0..1): blue for a wire at T_bias, cyan a
quarter of the way, yellow half-way, red at the limit. Hues a reader tells apart at a glance that stay apart
from the white bones and the grey background; the heat threshold (30 kgf on a 2..55 kgf scale) falls in
yellow-orange."""


class TensionScale:
    """Colours (RGB, 0..1) of wire tensions (N) between ``low`` (T_bias, N) and ``high`` (the load cell's
    limit, N)."""

    def __init__(self, low: float, high: float):
        if not high > low:
            raise ValueError(f'the scale needs high > low, got {low} .. {high} N')
        self.low = float(low)
        self.high = float(high)
        self._fractions = np.array([f for f, _ in SCALE_STOPS])
        self._rgb = np.array([c for _, c in SCALE_STOPS])

    @classmethod
    def of(cls, description) -> 'TensionScale':
        """The scale of a robot: T_bias to the load cell's limit of its muscle module."""
        return cls(description.module.bias_tension, description.module.load_cell_limit)

    def fraction(self, tension) -> np.ndarray:
        """Where ``tension`` (N) lies on the scale: 0 at T_bias, 1 at the limit, clipped to 0..1."""
        return np.clip((np.asarray(tension, dtype=float) - self.low) / (self.high - self.low), 0.0, 1.0)

    def rgb(self, tension) -> np.ndarray:
        """RGB (0..1), shape ``tension.shape + (3,)``, of tensions (N)."""
        f = self.fraction(tension)
        return np.stack([np.interp(f, self._fractions, self._rgb[:, k]) for k in range(3)], axis=-1)

    def rgba(self, tension) -> np.ndarray:
        """RGBA (0..1, opaque), for MuJoCo's ``tendon_rgba``."""
        rgb = self.rgb(tension)
        return np.concatenate([rgb, np.ones(rgb.shape[:-1] + (1,))], axis=-1)

    def rgb8(self, tension) -> np.ndarray:
        """RGB as 8-bit values (0..255), as the images hold them."""
        return np.round(self.rgb(tension) * 255.0).astype(np.uint8)
