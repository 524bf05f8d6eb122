"""Compiled (numba) evaluation of a MusclePolynomialModel: lengths, Jacobian and Hessians in one call, without
the per-group Python loop of ``MusclePolynomialModel.evaluate`` (the numpy reference it is tested against,
test_polynomial_kernel.py).

The reference's arithmetic: the scaled angles, the monomials (``pow`` of the same libm, the product over the
variables in the same order) and the lengths (the matrix-vector product through the BLAS routine numpy's
matmul picks: ``dgemv``, or ``ddot`` for a one-row matrix, with the same layout) are bit for bit the
reference's. The derivatives are plain loops over the monomials each derivative uses (its other coefficients
are zero: 84 and 28 of the 210 monomials of 6 joints at degree 4 for the gradient and the Hessian), summed in
monomial order: one joint's muscles (the elbow's) get the reference's numbers bit for bit, since numpy sums
such a one-row product with ddot, which adds in that order; over several joints BLAS adds in blocks, and the
kernel agrees with it to rounding (test_polynomial_kernel.py: 1e-12 relative). No fastmath (no FMA
contraction, no reassociation), no threads: deterministic.

``pack(model)`` flattens the model's muscle groups (``_MuscleGroup``: muscles that share joints and monomials)
into one tuple of arrays, built once; ``evaluate(packed, q, lengths, jacobian, hessians, what)`` writes into
caller-owned arrays (zeroed once by the caller: the entries outside a muscle's joints are never written).
Compilation is cached on disk (``cache=True``, numba's __pycache__ beside this file, or NUMBA_CACHE_DIR; an
unwritable install directory makes numba fall back to a per-user cache directory).
"""

import numba
import numpy as np

LENGTHS, JACOBIAN, HESSIANS = 1, 2, 4
"""Bits of ``what``: which outputs ``evaluate`` fills."""


def pack(model) -> tuple:
    """The model's groups as flat arrays: (centre, half_range, row_ptr, rows, var_ptr, joints, terms, exp_ptr,
    exponents, coef_ptr, coefficients, grad_terms, grad_ptr, gradient, hess_terms, hess_ptr, hessian). Per group
    g: its muscle rows ``rows[row_ptr[g]:row_ptr[g+1]]``, crossed joints ``joints[var_ptr[g]:var_ptr[g+1]]``,
    ``terms[g]`` monomials with exponents (terms, vars), coefficients (muscles, terms), the gradient's
    (muscles, grad_terms, vars) and the Hessian's (muscles, hess_terms, vars, vars) coefficients, each flattened
    in C order from its offset."""
    groups = model._groups
    row_ptr, var_ptr, exp_ptr, coef_ptr = ([0] for _ in range(4))
    for g in groups:
        k, v, t = len(g.rows), len(g.joint_indices), g.coefficients.shape[1]
        row_ptr.append(row_ptr[-1] + k)
        var_ptr.append(var_ptr[-1] + v)
        exp_ptr.append(exp_ptr[-1] + t * v)
        coef_ptr.append(coef_ptr[-1] + k * t)

    def flat(arrays, dtype):
        arrays = [np.ascontiguousarray(a, dtype=dtype).ravel() for a in arrays]
        return np.concatenate(arrays) if arrays else np.zeros(0, dtype=dtype)

    # The derivative matrices, truncated to the monomials any of them uses (``_MuscleGroup.gradient_terms``,
    # ``hessian_terms``: by the basis, not by the values, so that every model of the same monomials has the
    # same layout) and stored term-major, (muscles, terms, vars) and (muscles, terms, vars, vars), for the
    # kernel's loop over the terms.
    grad_terms = [g.gradient_terms for g in groups]
    hess_terms = [g.hessian_terms for g in groups]
    gradients = [np.moveaxis(g.gradient[..., :u], -1, 1) for g, u in zip(groups, grad_terms)]
    hessians = [np.moveaxis(g.hessian[..., :u], -1, 1) for g, u in zip(groups, hess_terms)]
    index = np.int64
    return (np.ascontiguousarray(model.centre, dtype=float), np.ascontiguousarray(model.half_range, dtype=float),
            np.array(row_ptr, dtype=index), flat([g.rows for g in groups], index),
            np.array(var_ptr, dtype=index), flat([g.joint_indices for g in groups], index),
            np.array([g.coefficients.shape[1] for g in groups], dtype=index),
            np.array(exp_ptr, dtype=index), flat([g.exponents for g in groups], index),
            np.array(coef_ptr, dtype=index), flat([g.coefficients for g in groups], float),
            np.array(grad_terms, dtype=index), pointers(gradients), flat(gradients, float),
            np.array(hess_terms, dtype=index), pointers(hessians), flat(hessians, float))


COEFFICIENTS, GRADIENT, HESSIAN = 10, 13, 16
"""Positions in ``pack``'s tuple of the arrays that depend on the coefficients; the others depend on the
muscles, joints and monomials only."""


class PackLayout:
    """``pack`` for every model of the same muscles, joints and monomials (a learned model and the one it
    corrects): the arrays of the basis are kept, and a model's coefficient arrays are gathered into their
    places with the arithmetic of ``_MusclePolynomial``'s derivative tables, (c e_j) s_j and
    ((c e_j) e_k)(s_j s_k), so that ``PackLayout(a).pack(coefficients of b)`` equals ``pack(b)`` bit for bit
    (test_polynomial_kernel.py) at a few vector operations instead of a rebuild."""

    def __init__(self, model):
        self.template = pack(model)
        offsets = np.concatenate([[0], np.cumsum([len(m.coefficients) for m in model._muscles])])
        coefficient_source, grad_maps, hess_maps = [], [], []
        for g in model._groups:
            first = g.members[0]
            v, t = len(first.joint_indices), len(first.exponents)
            (g_var, g_term, g_source, g_factor), (h_var, h_var2, h_term, h_source, h_f1, h_f2) = \
                first.derivative_maps
            u, w = g.gradient_terms, g.hessian_terms
            for row, m in zip(g.rows, g.members):
                coefficient_source.append(offsets[row] + np.arange(t))
                # Flat position in the (muscles, u, vars) and (muscles, w, vars, vars) blocks, C order.
                grad_maps.append((((g_term * v) + g_var), offsets[row] + g_source, g_factor,
                                  m.scale[g_var], u * v))
                hess_maps.append((((h_term * v) + h_var) * v + h_var2, offsets[row] + h_source, h_f1, h_f2,
                                  np.outer(m.scale, m.scale)[h_var, h_var2], w * v * v))
        self._coefficient_source = np.concatenate(coefficient_source).astype(np.int64)
        self._grad = self._concatenated(grad_maps, 3)
        self._hess = self._concatenated(hess_maps, 4)

    @staticmethod
    def _concatenated(maps, values: int):
        # Each member's block follows the previous member's: shift its positions by the blocks before it.
        sizes = [m[-1] for m in maps]
        starts = np.concatenate([[0], np.cumsum(sizes)[:-1]]).astype(np.int64)
        positions = np.concatenate([m[0] + s for m, s in zip(maps, starts)]).astype(np.int64)
        columns = [np.concatenate([m[1 + i] for m in maps]) for i in range(values)]
        return (positions, columns[0].astype(np.int64), *[c.astype(float) for c in columns[1:]],
                int(sum(sizes)))

    def pack(self, coefficients) -> tuple:
        """``pack`` of the model with these coefficient arrays (one per muscle, in muscle order)."""
        flat = np.concatenate([np.asarray(c, dtype=float) for c in coefficients])
        packed = list(self.template)
        packed[COEFFICIENTS] = flat[self._coefficient_source]
        positions, source, factor, scale, size = self._grad
        gradient = np.zeros(size)
        gradient[positions] = (flat[source] * factor) * scale
        packed[GRADIENT] = gradient
        positions, source, factor, factor2, scale2, size = self._hess
        hessian = np.zeros(size)
        hessian[positions] = ((flat[source] * factor) * factor2) * scale2
        packed[HESSIAN] = hessian
        return tuple(packed)


def pointers(arrays) -> np.ndarray:
    return np.concatenate([[0], np.cumsum([a.size for a in arrays])]).astype(np.int64)


@numba.njit(cache=True)
def matvec(a, b, out):
    """out = a @ b (a C-contiguous 2-D, b 1-D) as numpy's matmul computes it: ddot for one row, else dgemv."""
    if a.shape[0] == 1:
        out[0] = np.dot(a[0], b)
    else:
        out[:] = np.dot(a, b)


@numba.njit(cache=True)
def evaluate(packed, q, lengths, jacobian, hessians, what):
    """Fill ``lengths`` (muscles), ``jacobian`` (muscles, joints) and/or ``hessians`` (muscles, joints, joints)
    at joint angles ``q`` (rad), as selected by the bits of ``what``."""
    (centre, half_range, row_ptr, rows, var_ptr, joints, terms, exp_ptr, exponents, coef_ptr, coefficients,
     grad_terms, grad_ptr, gradient, hess_terms, hess_ptr, hessian) = packed
    x = (q - centre) / half_range
    for g in range(len(terms)):
        r0, r1 = row_ptr[g], row_ptr[g + 1]
        v0, v1 = var_ptr[g], var_ptr[g + 1]
        k, v, t = r1 - r0, v1 - v0, terms[g]
        e = exponents[exp_ptr[g]:exp_ptr[g + 1]].reshape((t, v))
        # The basis as _MusclePolynomial._basis: x_j ** p for every power, then the product over the
        # variables, left to right.
        max_power = 0
        for i in range(t * v):
            max_power = max(max_power, exponents[exp_ptr[g] + i])
        table = np.empty((v, max_power + 1))
        for j in range(v):
            xj = x[joints[v0 + j]]
            for p in range(max_power + 1):
                table[j, p] = xj ** float(p)
        basis = np.empty(t)
        for i in range(t):
            b = table[0, e[i, 0]]
            for j in range(1, v):
                b *= table[j, e[i, j]]
            basis[i] = b
        if what & LENGTHS:
            value = np.empty(k)
            matvec(coefficients[coef_ptr[g]:coef_ptr[g + 1]].reshape((k, t)), basis, value)
            for i in range(k):
                lengths[rows[r0 + i]] = value[i]
        if what & JACOBIAN:
            u = grad_terms[g]
            grad = gradient[grad_ptr[g]:grad_ptr[g + 1]].reshape((k, u, v))
            acc = np.empty(v)
            for i in range(k):
                # sum over the terms in their order, one accumulator per joint (as ddot sums one row)
                acc[:] = 0.0
                for term in range(u):
                    b = basis[term]
                    for j in range(v):
                        acc[j] += grad[i, term, j] * b
                for j in range(v):
                    jacobian[rows[r0 + i], joints[v0 + j]] = acc[j]
        if what & HESSIANS:
            u = hess_terms[g]
            hess = hessian[hess_ptr[g]:hess_ptr[g + 1]].reshape((k, u, v, v))
            acc2 = np.empty((v, v))
            for i in range(k):
                acc2[:, :] = 0.0
                for term in range(u):
                    b = basis[term]
                    for j in range(v):
                        for jj in range(v):
                            acc2[j, jj] += hess[i, term, j, jj] * b
                for j in range(v):
                    for jj in range(v):
                        hessians[rows[r0 + i], joints[v0 + j], joints[v0 + jj]] = acc2[j, jj]
