"""Physical constants every model shares: the geometric model's statics and the MJCF importer's check of an
imported model's gravity read them here."""

import numpy as np

GRAVITY = np.array([0.0, 0.0, -9.81])
"""m/s^2, world frame: MuJoCo's default, which the sim's MJCF (mjcf.py) keeps."""
