"""Compiled (numba) step of every group filter of a GroupedJointAngleEKF in one call: the prediction, the
linearisation (kengoro_description.polynomial_kernel), the information-form update and the range clip of
``JointAngleEKF.advance``, the numpy/filterpy reference it is tested against (test_ekf_kernel.py).

Bit for bit the reference's arithmetic: every product goes through the BLAS routine numpy picks for it
(dgemv for a matrix times a vector, dgemm for two matrices, ddot for a one-row matrix, with the operands'
layouts of the reference: ``H^T R^-1`` is Fortran-ordered there, as ``H.T * r`` makes it) and each inverse
through LAPACK's dgesv on the identity (numpy's ``inv``); the elementwise steps are the same IEEE operations
in the same order. No fastmath, no threads: deterministic.

State per group e (flat arrays, offsets from the joint and muscle pointers): x (2n) and P ((2n)^2, C order);
F and Q of the current dt likewise (the caller rebuilds them when dt changes).
"""

import numba
import numpy as np

from kengoro_description import polynomial_kernel

_LHJ = polynomial_kernel.LENGTHS | polynomial_kernel.JACOBIAN | polynomial_kernel.HESSIANS


@numba.njit(cache=True)
def _inverse(a):
    # numpy.linalg.inv: dgesv with the identity on the right-hand side.
    return np.linalg.solve(a, np.eye(a.shape[0]))


@numba.njit(cache=True)
def step(predict, joint_ptr, joints, muscle_ptr, muscles, polynomials, x_all, p_all, f_all, q_all,
         inverse_noise, lower, upper, lengths, velocities, angles_out, velocities_out):
    """Advance every group filter with the measurement (``lengths``, ``velocities``: all muscles, m and m/s);
    ``predict`` False for the first measurement (update only). ``polynomials``: per group, the packed subset
    polynomial model (polynomial_kernel.pack). Writes the new state into x_all, p_all and the estimate into
    ``angles_out``, ``velocities_out`` (joint order)."""
    for e in range(len(joint_ptr) - 1):
        j0, j1 = joint_ptr[e], joint_ptr[e + 1]
        m0, m1 = muscle_ptr[e], muscle_ptr[e + 1]
        n, m = j1 - j0, m1 - m0
        s0, s1 = 2 * j0, 2 * j1
        c0, c1 = 4 * _square_offset(joint_ptr, e), 4 * _square_offset(joint_ptr, e + 1)
        x = x_all[s0:s1]
        P = p_all[c0:c1].reshape((2 * n, 2 * n))
        if predict:
            F = f_all[c0:c1].reshape((2 * n, 2 * n))
            Q = q_all[c0:c1].reshape((2 * n, 2 * n))
            # filterpy: x = F x + B u (B = 0, u = 0); P = F P F^T + Q.
            x[:] = np.dot(F, x) + 0.0
            P[:, :] = np.dot(np.dot(F, P), F.T) + Q
        # z = [l, l_dot] of the group's muscles.
        z = np.empty(2 * m)
        for i in range(m):
            z[i] = lengths[muscles[m0 + i]]
            z[m + i] = velocities[muscles[m0 + i]]
        # h(x), H = dh/dx (JointAngleEKF.linearise).
        theta = x[:n].copy()
        theta_dot = x[n:].copy()
        poly_lengths = np.empty(m)
        jac = np.zeros((m, n))
        hess = np.zeros((m, n, n))
        polynomial_kernel.evaluate(polynomials[e], theta, poly_lengths, jac, hess, _LHJ)
        H = np.zeros((2 * m, 2 * n))
        row = np.empty(n)
        for i in range(m):
            polynomial_kernel.matvec(hess[i], theta_dot, row)
            for j in range(n):
                H[i, j] = jac[i, j]
                H[m + i, j] = row[j]
                H[m + i, n + j] = jac[i, j]
        h = np.empty(2 * m)
        h[:m] = poly_lengths
        polynomial_kernel.matvec(jac, theta_dot, h[m:])
        # Information-form update (JointAngleEKF._update); weighted = H^T R^-1, Fortran-ordered as in numpy.
        weighted_t = np.empty((2 * m, 2 * n))
        for k in range(2 * m):
            for i in range(2 * n):
                weighted_t[k, i] = H[k, i] * inverse_noise[2 * m0 + k]
        weighted = weighted_t.T
        information = _inverse(P) + np.dot(weighted, H)
        posterior = _inverse(information)
        posterior = (posterior + posterior.T) / 2.0
        x[:] = x + np.dot(posterior, np.dot(weighted, z - h))
        P[:, :] = posterior
        # JointAngleEKF._keep_in_range.
        for j in range(n):
            joint = joints[j0 + j]
            angle, rate = x[j], x[n + j]
            lo, hi = lower[joint], upper[joint]
            if (angle < lo and rate < 0.0) or (angle > hi and rate > 0.0):
                rate = 0.0
            if angle < lo:
                angle = lo
            elif angle > hi:
                angle = hi
            x[j], x[n + j] = angle, rate
            angles_out[joint] = angle
            velocities_out[joint] = rate


@numba.njit(cache=True)
def _square_offset(joint_ptr, e):
    """Sum of n^2 over the groups before e: the offset / 4 of group e's (2n x 2n) matrices."""
    total = 0
    for g in range(e):
        n = joint_ptr[g + 1] - joint_ptr[g]
        total += n * n
    return total
