"""The vision stand-in: rate, latency, noise and drop-outs as set, the same frames for the same seed."""

import numpy as np

from kengoro_sim.vision import VisionStandIn

TICK_NS = 2_000_000     # 500 Hz


def truth(tick):
    """True angles (rad) that tell the ticks apart."""
    return np.array([0.001 * tick, -0.2, 0.3 + 0.002 * tick])


def run(camera, seconds=20.0):
    """(release ns, capture ns, angle error rad or None) of every frame released."""
    frames = []
    for k in range(int(seconds * 1e9 / TICK_NS)):
        for capture_ns, angles in camera.tick(k * TICK_NS, truth(k)):
            error = None if angles is None else angles - truth(capture_ns // TICK_NS)[[0, 2]]
            frames.append((k * TICK_NS, capture_ns, error))
    return frames


def test_frames_come_at_the_rate_with_the_latency_noise_and_dropouts_set():
    camera = VisionStandIn([0, 2], rate=30.0, latency=0.05, noise_std=0.01, dropout=0.1, seed=4)
    frames = run(camera)
    captures = np.array([c for _, c, _ in frames])
    released = np.array([t for t, _, _ in frames])
    assert camera.frames_captured == 600                 # 20 s at 30 Hz
    assert len(frames) == 599                            # the last one is still on its way
    # Captured at the first tick at or after n / 30 s: 33.3 ms apart, give or take a tick.
    np.testing.assert_allclose(np.diff(captures) * 1e-9, 1 / 30, atol=TICK_NS * 1e-9)
    # Released at the first tick at or after capture + 50 ms.
    assert np.all(released - captures >= 50_000_000) and np.all(released - captures < 50_000_000 + TICK_NS)
    lost = [a is None for _, _, a in frames]
    assert 0.06 < np.mean(lost) < 0.14                   # 10 % of 600 frames, 3 sigma = 3.7 %
    errors = np.array([a for _, _, a in frames if a is not None])
    assert abs(errors.std() - 0.01) < 0.001 and abs(errors.mean()) < 0.002


def test_the_same_seed_gives_the_same_frames_and_another_seed_others():
    def frames(seed):
        return [(t, c, None if a is None else a.tobytes()) for t, c, a in
                run(VisionStandIn([0, 2], dropout=0.2, seed=seed), 2.0)]
    assert frames(1) == frames(1)
    assert frames(1) != frames(2)
