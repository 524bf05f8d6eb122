"""Joint-angle EKF (Okubo et al., as used by the paper): joint angles cannot be measured on the ball joints of
Kengoro, so they are estimated from the muscle lengths and velocities the muscle modules report. No rclpy.

State x = [theta (n, rad), theta_dot (n, rad/s)].
Process: constant velocity, theta' = theta + dt theta_dot, with white acceleration noise of standard
deviation ``acceleration_noise`` (rad/s^2) per joint (the discrete white-noise-acceleration model:
Q = sigma_a^2 [[dt^4/4, dt^3/2], [dt^3/2, dt^2]] per joint).
Measurement z = [l (m muscles, m), l_dot (m, m/s)], h(x) = [poly(theta), G(theta) theta_dot] with the
muscle polynomial model (G = dl/dtheta from its analytic derivative). The Jacobian is
H = [[G, 0], [d(G theta_dot)/dtheta, G]], where d(G theta_dot)/dtheta [i, j] = sum_k d2l_i/dtheta_j dtheta_k
theta_dot_k is taken *analytically* from the polynomial's second derivatives (nothing neglected).

The update is done in information form, P+ = (P^-1 + H^T R^-1 H)^-1, x+ = x + P+ H^T R^-1 (z - h(x)): the
same posterior as the gain form K = P H^T (H P H^T + R)^-1 (the matrix inversion lemma; R is diagonal),
but it inverts only 2n x 2n matrices, so its cost is linear in the muscles (the gain form inverts the
2m x 2m innovation covariance: cubic in the muscles, 0.3 ms of a 26-muscle leg's 0.4 ms). filterpy's
ExtendedKalmanFilter holds the state and does the prediction.

The filter time step is the difference of consecutive measurement stamps (sim time); the first
measurement only updates (dt = 0). After each update the angle is clipped into the joint range and a
velocity pointing further out of the range at a limit is set to zero, so the estimate never leaves the range
(the joint cannot either); the covariance is left as the filter computed it.

``GroupedJointAngleEKF`` runs one such filter per muscle group (RobotDescription.muscle_groups: each arm, each
leg, the trunk, the neck of the body): no muscle couples two groups, so the filters are independent and the
cost is the sum over the groups (a filter's update is cubic in its group's size, not in the whole body's).
"""

import numpy as np
from filterpy.kalman import ExtendedKalmanFilter

from aic_common.constants import MUSCLE_LENGTH_UNCERTAINTY

from . import ekf_kernel

NODE_NOISE = {'length_noise': MUSCLE_LENGTH_UNCERTAINTY, 'velocity_noise': 1e-2, 'acceleration_noise': 50.0,
              'initial_angle_std': 0.05, 'initial_velocity_std': 0.1}
"""The joint_angle_ekf node's noise parameters unless told otherwise (m, m/s, rad/s^2, rad, rad/s; their
meaning in JointAngleEKF): the defaults of its declare calls, and of an offline replay of a run
(aic_analysis ekf_noise). How they were chosen: docs/architecture.md, "Defaults, and where each lives"."""


def check_measurement(m: int, last_time_ns, time_ns: int, lengths, velocities):
    """(lengths, velocities) as float arrays; ValueError unless both have ``m`` finite values and
    ``time_ns`` is after ``last_time_ns``."""
    lengths = np.asarray(lengths, dtype=float)
    velocities = np.asarray(velocities, dtype=float)
    if lengths.shape != (m,) or velocities.shape != (m,):
        raise ValueError(f'expected {m} lengths and velocities')
    if not (np.all(np.isfinite(lengths)) and np.all(np.isfinite(velocities))):
        raise ValueError('non-finite measurement')
    if last_time_ns is not None and time_ns <= last_time_ns:
        raise ValueError(f'time {time_ns} ns is not after the previous {last_time_ns} ns')
    return lengths, velocities


class JointAngleEKF:
    """EKF over joint angles and velocities, driven by muscle lengths (m) and velocities (m/s).

    ``polynomial``: a kengoro_description MusclePolynomialModel (lengths, jacobian, hessians).
    ``lower``/``upper``: joint range (rad). ``initial_angles``: the start estimate (rad), usually the
    calibration posture. ``initial_angle_std`` (rad) and ``initial_velocity_std`` (rad/s): start
    uncertainty.
    """

    def __init__(self, polynomial, lower, upper, initial_angles, length_noise=MUSCLE_LENGTH_UNCERTAINTY,
                 velocity_noise=1e-2, acceleration_noise=50.0, initial_angle_std=1.0, initial_velocity_std=1.0):
        self.polynomial = polynomial
        self.lower = np.asarray(lower, dtype=float)
        self.upper = np.asarray(upper, dtype=float)
        self.n = len(self.lower)
        self.m = len(polynomial.muscle_names)
        if length_noise <= 0 or velocity_noise <= 0 or acceleration_noise <= 0:
            raise ValueError('noise standard deviations must be positive')
        self.acceleration_noise = float(acceleration_noise)
        self._filter = ExtendedKalmanFilter(dim_x=2 * self.n, dim_z=2 * self.m)
        x0 = np.concatenate([np.clip(np.asarray(initial_angles, dtype=float), self.lower, self.upper),
                             np.zeros(self.n)])
        self._filter.x = x0.reshape(-1, 1)
        self._filter.P = np.diag([initial_angle_std ** 2] * self.n + [initial_velocity_std ** 2] * self.n)
        self._filter.R = np.diag([length_noise ** 2] * self.m + [velocity_noise ** 2] * self.m)
        self._inverse_noise = 1.0 / np.diag(self._filter.R)
        self._transition_cache = (None, None)
        self.last_time_ns = None

    @property
    def angles(self) -> np.ndarray:
        """Estimated joint angles (rad)."""
        return self._filter.x[:self.n, 0].copy()

    @property
    def velocities(self) -> np.ndarray:
        """Estimated joint velocities (rad/s)."""
        return self._filter.x[self.n:, 0].copy()

    @property
    def covariance(self) -> np.ndarray:
        return self._filter.P.copy()

    def linearise(self, x: np.ndarray):
        """(h(x), H = dh/dx) from one evaluation of the polynomials: h(x) = [l(theta), G(theta) theta_dot] as
        a column (2m, 1) and H (2m, 2n)."""
        x = np.asarray(x, dtype=float).ravel()
        theta, theta_dot = x[:self.n], x[self.n:]
        lengths, jac, hessians = self.polynomial.evaluate_reference(theta)
        m, n = jac.shape
        H = np.zeros((2 * m, 2 * n))
        H[:m, :n] = jac
        H[m:, :n] = hessians @ theta_dot                           # d(G theta_dot)/dtheta
        H[m:, n:] = jac
        return np.concatenate([lengths, jac @ theta_dot]).reshape(-1, 1), H

    def measurement(self, x: np.ndarray) -> np.ndarray:
        """h(x) = [l(theta), G(theta) theta_dot] as a column (2m, 1)."""
        return self.linearise(x)[0]

    def measurement_jacobian(self, x: np.ndarray) -> np.ndarray:
        """H = dh/dx, (2m, 2n)."""
        return self.linearise(x)[1]

    def _transition(self, dt: float):
        # The step is the same tick after tick: build F and Q once per distinct dt.
        if self._transition_cache[0] != dt:
            self._transition_cache = (dt, self._build_transition(dt))
        return self._transition_cache[1]

    def _build_transition(self, dt: float):
        eye = np.eye(self.n)
        transition = np.block([[eye, dt * eye], [np.zeros_like(eye), eye]])
        q = self.acceleration_noise ** 2
        noise = q * np.block([[dt ** 4 / 4 * eye, dt ** 3 / 2 * eye], [dt ** 3 / 2 * eye, dt ** 2 * eye]])
        return transition, noise

    def step(self, time_ns: int, lengths, velocities):
        """Predict to ``time_ns`` (sim time, ns) and update with muscle lengths (m) and velocities (m/s),
        muscle order. Returns (angles rad, velocities rad/s). A time not after the previous one raises
        ValueError (the node's TickGate keeps repeats and old stamps away)."""
        lengths, velocities = check_measurement(self.m, self.last_time_ns, time_ns, lengths, velocities)
        self.advance(time_ns, lengths, velocities)
        return self.angles, self.velocities

    def advance(self, time_ns: int, lengths: np.ndarray, velocities: np.ndarray) -> np.ndarray:
        """``step`` without the checks, for a caller that made them (GroupedJointAngleEKF, once for all
        its groups). Returns the state (angles rad, then velocities rad/s) as a view: copy to keep it."""
        if self.last_time_ns is not None:
            dt = (time_ns - self.last_time_ns) * 1e-9
            self._filter.F, self._filter.Q = self._transition(dt)
            self._filter.predict()
        self.last_time_ns = int(time_ns)
        z = np.concatenate([lengths, velocities]).reshape(-1, 1)
        h, H = self.linearise(self._filter.x)
        self._update(z, h, H)
        self._keep_in_range()
        return self._filter.x[:, 0]

    def _update(self, z: np.ndarray, h: np.ndarray, H: np.ndarray) -> None:
        """The EKF measurement update in information form (module docstring), linearised at the prior."""
        f = self._filter
        weighted = H.T * self._inverse_noise                      # H^T R^-1, (2n, 2m)
        information = np.linalg.inv(f.P) + weighted @ H
        posterior = np.linalg.inv(information)
        posterior = (posterior + posterior.T) / 2.0               # symmetric against rounding
        f.x = f.x + posterior @ (weighted @ (z - h))
        f.P = posterior

    def _keep_in_range(self):
        x = self._filter.x
        theta, theta_dot = x[:self.n, 0], x[self.n:, 0]
        at_lower, at_upper = theta < self.lower, theta > self.upper
        theta_dot[(at_lower & (theta_dot < 0)) | (at_upper & (theta_dot > 0))] = 0.0
        x[:self.n, 0] = np.clip(theta, self.lower, self.upper)
        x[self.n:, 0] = theta_dot


class GroupedJointAngleEKF:
    """One JointAngleEKF per muscle group, with the interface of JointAngleEKF over all joints and muscles.

    ``groups``: (joint indices, muscle indices) per group, as RobotDescription.muscle_groups returns; the
    other arguments as JointAngleEKF's, over all joints. A joint of a group without muscles keeps its
    initial angle and zero velocity (nothing measures it).

    ``compiled`` (default): every group's step in one call of the numba kernel ``ekf_kernel.step``, with the
    state in flat arrays; False runs each group's JointAngleEKF (numpy and filterpy, the reference the kernel
    is tested against: the same result bit for bit, test_ekf_kernel.py). The filters in ``filters`` hold the
    start state and build F and Q; in compiled mode they are not stepped.
    """

    def __init__(self, polynomial, lower, upper, initial_angles, groups, compiled=True, **noise):
        lower, upper = np.asarray(lower, dtype=float), np.asarray(upper, dtype=float)
        start = np.clip(np.asarray(initial_angles, dtype=float), lower, upper)
        self.n, self.m = len(lower), len(polynomial.muscle_names)
        self._angles, self._velocities = start.copy(), np.zeros(self.n)
        self.filters = [(np.asarray(joints), np.asarray(muscles),
                         JointAngleEKF(polynomial.subset(joints, muscles), lower[joints], upper[joints],
                                       start[joints], **noise))
                        for joints, muscles in groups if len(muscles)]
        self.compiled = bool(compiled)
        self._last_time_ns = None
        if self.compiled:
            self._pack(lower, upper)

    def _pack(self, lower, upper):
        """The filters' constants and state as the kernel's flat arrays (built once)."""
        def pointers(sizes):
            return np.concatenate([[0], np.cumsum(sizes)]).astype(np.int64)

        ekfs = [ekf for _, _, ekf in self.filters]
        self._joint_ptr = pointers([ekf.n for ekf in ekfs])
        self._muscle_ptr = pointers([ekf.m for ekf in ekfs])
        self._joints = np.concatenate([j for j, _, _ in self.filters]).astype(np.int64) if ekfs else \
            np.zeros(0, dtype=np.int64)
        self._muscles = np.concatenate([mu for _, mu, _ in self.filters]).astype(np.int64) if ekfs else \
            np.zeros(0, dtype=np.int64)
        self._polynomials = tuple(ekf.polynomial.packed() for ekf in ekfs)
        def flat(arrays):
            return np.concatenate([np.ravel(a) for a in arrays]) if arrays else np.zeros(0)
        self._x = flat([ekf._filter.x for ekf in ekfs])
        self._P = flat([ekf._filter.P for ekf in ekfs])
        self._inverse_noise = flat([ekf._inverse_noise for ekf in ekfs])
        self._F, self._Q = np.zeros_like(self._P), np.zeros_like(self._P)
        self._dt = None
        self._lower, self._upper = np.ascontiguousarray(lower), np.ascontiguousarray(upper)

    def _transition(self, dt: float) -> None:
        # F and Q of every group, rebuilt only when dt changes (the same tick after tick).
        if self._dt != dt:
            built = [ekf._transition(dt) for _, _, ekf in self.filters]
            self._F[:] = np.concatenate([f.ravel() for f, _ in built])
            self._Q[:] = np.concatenate([q.ravel() for _, q in built])
            self._dt = dt

    def set_polynomial(self, polynomial) -> None:
        """Put another muscle model (the same muscles, joints and monomials: a learned one) in force from the
        next step on; the state and the covariance are kept."""
        for joints, muscles, ekf in self.filters:
            ekf.polynomial = polynomial.subset(joints, muscles)
        if self.compiled:
            self._polynomials = tuple(ekf.polynomial.packed() for _, _, ekf in self.filters)

    @property
    def last_time_ns(self):
        """Stamp (ns) of the last measurement, None before the first."""
        if self.compiled:
            return self._last_time_ns
        return self.filters[0][2].last_time_ns if self.filters else None

    @property
    def angles(self) -> np.ndarray:
        """Estimated joint angles (rad)."""
        return self._angles.copy()

    @property
    def velocities(self) -> np.ndarray:
        """Estimated joint velocities (rad/s)."""
        return self._velocities.copy()

    @staticmethod
    def _writable(values: np.ndarray) -> np.ndarray:
        """``values`` as a writable contiguous array: numba compiles a kernel per array flag, and a decoded
        message's views are read-only; the set-up compiles the writable one (scripts/warm_kernels.py)."""
        values = np.ascontiguousarray(values)
        return values if values.flags.writeable else values.copy()

    def step(self, time_ns: int, lengths, velocities):
        """As JointAngleEKF.step, every group's filter with its own muscles; the measurement is checked once
        for all of them."""
        lengths, velocities = check_measurement(self.m, self.last_time_ns, time_ns, lengths, velocities)
        if not self.compiled:
            for joints, muscles, ekf in self.filters:
                x = ekf.advance(time_ns, lengths[muscles], velocities[muscles])
                self._angles[joints], self._velocities[joints] = x[:ekf.n], x[ekf.n:]
            return self.angles, self.velocities
        predict = self._last_time_ns is not None
        if predict:
            self._transition((time_ns - self._last_time_ns) * 1e-9)
        if self.filters:
            ekf_kernel.step(predict, self._joint_ptr, self._joints, self._muscle_ptr, self._muscles,
                            self._polynomials, self._x, self._P, self._F, self._Q, self._inverse_noise,
                            self._lower, self._upper, self._writable(lengths), self._writable(velocities),
                            self._angles, self._velocities)
        self._last_time_ns = int(time_ns)
        return self.angles, self.velocities
