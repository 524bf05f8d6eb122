"""The vision stand-in: joint angles as a camera tracking marker plates would report them. No rclpy.

A camera on the head tracks a marker plate on each of the scapula (acromion), the humerus and the forearm. A
plate gives its body's orientation; the orientation of the scapula relative to the (fixed) thorax fixes the
girdle's three hinges (scapula_elevation, scapula_abduction, scapula_upward_rotation: three independent axes),
the humerus relative to the scapula the glenohumeral three, the forearm relative to the humerus the elbow.
So for the arm every joint is observable, and ``observed_joints`` names the joints a robot's marker chain
makes observable (default: all of the description's). The stand-in does not model the plates' geometry: it
takes the true angles of those joints and adds what makes a camera a camera:

- frames at ``rate`` (Hz; default 30 Hz, a common machine-vision camera), captured at the first control tick
  at or after each frame time n / rate;
- ``latency`` (s; default 0.05 s: exposure, transfer and marker detection, 1.5 frames): a frame is released at
  the first tick at or after its capture time plus the latency, stamped with its capture time;
- Gaussian angle noise of ``noise_std`` (rad; default 0.5 deg, a plate of a few cm seen from 0.5-1 m);
- drop-outs (occlusion, motion blur): each frame is lost with probability ``dropout`` (default 0.05), and is
  then released with no joint in it: a tracker reports every frame, and says when it saw no marker.

Random numbers come from ``numpy.random.default_rng(seed)``, drawn in the same amount for every frame (the
noise and the drop-out), so the frames are a function of the seed and the trajectory: lockstep stays
bit-identical.
"""

from collections import deque

import numpy as np

RATE = 30.0
"""Hz: frames per second."""
LATENCY = 0.05
"""s: capture to release."""
NOISE_STD = float(np.radians(0.5))
"""rad: angle noise per observed joint and frame."""
DROPOUT = 0.05
"""Probability that a frame sees no marker."""


class VisionStandIn:
    """Frames of the joints at ``observed`` (indices into the joint order) from the true angles, tick by tick."""

    def __init__(self, observed, rate: float = RATE, latency: float = LATENCY, noise_std: float = NOISE_STD,
                 dropout: float = DROPOUT, seed: int = 0):
        if rate <= 0.0 or latency < 0.0 or noise_std < 0.0 or not 0.0 <= dropout <= 1.0:
            raise ValueError('rate > 0, latency >= 0, noise_std >= 0 and dropout in [0, 1] are required')
        self.observed = np.asarray(observed, dtype=int)
        self.frame_period_ns = 1e9 / float(rate)
        self.latency_ns = int(round(latency * 1e9))
        self.noise_std = float(noise_std)
        self.dropout = float(dropout)
        self._rng = np.random.default_rng(seed)
        self._next_frame = 0
        self._pending = deque()
        self.frames_captured = 0
        self.frames_dropped = 0

    def tick(self, time_ns: int, joint_positions) -> list:
        """Capture the frame due at this tick (if any) from the true ``joint_positions`` (rad, joint order)
        and return the frames released at it: (capture stamp ns, angles of the observed joints or None for a
        frame without markers), oldest first."""
        if time_ns >= self._next_frame * self.frame_period_ns:
            noise = self._rng.normal(0.0, self.noise_std, len(self.observed))
            lost = self._rng.random() < self.dropout
            angles = None if lost else np.asarray(joint_positions, dtype=float)[self.observed] + noise
            self._pending.append((int(time_ns), angles))
            self.frames_captured += 1
            self.frames_dropped += int(lost)
            # The next frame time after this tick (a tick period longer than a frame skips frames).
            self._next_frame = int(time_ns // self.frame_period_ns) + 1
        released = []
        while self._pending and self._pending[0][0] + self.latency_ns <= time_ns:
            released.append(self._pending.popleft())
        return released
