"""Replaying recorded muscle lengths through the joint-angle EKF, offline, to see what the filter sees: its
innovations, their covariance and the likelihood of the recording under a choice of noise parameters. No
rclpy.

Per measurement, after the prediction: the innovation y = z - h(x^-) and its covariance S = H P^- H^T + R.
If the filter's noise model is right, y is white with covariance S, so the normalised innovation squared
NIS = y^T S^-1 y has a chi-square distribution with 2m degrees of freedom (mean 2m), and the log-likelihood
of the whole recording is the sum of -1/2 (log det 2 pi S + NIS) (Bar-Shalom, Li, Kirubarajan, "Estimation
with Applications to Tracking and Navigation", 5.4; the maximum-likelihood identification of the noise
maximises it). The filter replayed is JointAngleEKF (numpy and filterpy, the reference of the node's
compiled kernel), stepped exactly as the node steps it."""

from dataclasses import dataclass

import numpy as np

from .ekf import JointAngleEKF


@dataclass
class Replay:
    """One recording through the filter: per measurement k (rows)."""

    angles: np.ndarray
    """(T, n) rad: the estimate after the update."""
    innovations: np.ndarray
    """(T, 2m): z - h(x^-), lengths (m) then velocities (m/s)."""
    nis: np.ndarray
    """(T,): y^T S^-1 y (dimensionless)."""
    log_likelihood: float
    """Sum over k >= 1 of -1/2 (log det 2 pi S + NIS): the first measurement, before any prediction, is
    left out (it holds the start uncertainty, not the noise)."""

    @property
    def degrees_of_freedom(self) -> int:
        return self.innovations.shape[1]


def replay(ekf: JointAngleEKF, stamps_ns, lengths, velocities) -> Replay:
    """Step ``ekf`` through the measurements (stamps ns, (T, m) lengths m, (T, m) velocities m/s) and
    collect the innovations before each update."""
    stamps_ns = np.asarray(stamps_ns, dtype=np.int64)
    lengths, velocities = np.asarray(lengths, dtype=float), np.asarray(velocities, dtype=float)
    count = len(stamps_ns)
    angles = np.zeros((count, ekf.n))
    innovations = np.zeros((count, 2 * ekf.m))
    nis = np.zeros(count)
    log_likelihood = 0.0
    f = ekf._filter
    for k in range(count):
        if ekf.last_time_ns is not None:
            f.F, f.Q = ekf._transition((stamps_ns[k] - ekf.last_time_ns) * 1e-9)
            f.predict()
        ekf.last_time_ns = int(stamps_ns[k])
        z = np.concatenate([lengths[k], velocities[k]]).reshape(-1, 1)
        h, H = ekf.linearise(f.x)
        y = z - h
        S = H @ f.P @ H.T + f.R
        sign, log_det = np.linalg.slogdet(2.0 * np.pi * S)
        nis[k] = (y.T @ np.linalg.solve(S, y)).item()
        if k > 0:
            log_likelihood += -0.5 * (log_det + nis[k]) if sign > 0 else -np.inf
        ekf._update(z, h, H)
        ekf._keep_in_range()
        innovations[k] = y[:, 0]
        angles[k] = ekf.angles
    return Replay(angles=angles, innovations=innovations, nis=nis, log_likelihood=log_likelihood)


def normalised_autocorrelation(innovations: np.ndarray, lags) -> np.ndarray:
    """Per lag, the autocorrelation of each innovation component (its mean removed) over its variance,
    averaged over the components: about 0 at every lag > 0 for a white sequence (within 1.96/sqrt(T) for
    95 % of lags), near 1 for a slowly varying one (a model error that moves with the posture)."""
    centred = innovations - innovations.mean(axis=0)
    variance = np.mean(centred ** 2, axis=0)
    used = variance > 0
    result = []
    for lag in lags:
        products = np.mean(centred[lag:, used] * centred[:len(centred) - lag, used], axis=0)
        result.append(float(np.mean(products / variance[used])))
    return np.array(result)
