"""Muscle lengths as polynomials of joint angles, fitted to the geometric model (Okubo et al., used by the
paper to obtain the muscle Jacobian G = dl/dtheta by differentiating the polynomial).

Each muscle's length is a polynomial of total degree <= ``degree`` in only the joints it crosses
(``Muscle.joints``). The variables are the joint angles scaled to [-1, 1] over the joint range,
x = (theta - centre) / half_range, which keeps the least-squares problem well conditioned. Units: lengths
in m, angles in rad, Jacobian in m/rad. Joint vectors are in ``description.joint_names`` order, muscle
vectors in ``description.muscle_names`` order.
"""

import functools
import itertools
from pathlib import Path

import numpy as np
import yaml

from . import polynomial_kernel
from .description import RobotDescription, load_description
from .geometric_model import GeometricModel

FORMAT_VERSION = 1
STALE_FILE_MARGIN = 1e-3
"""m: how far beyond twice its recorded fit error a loaded polynomial may be off the geometric model."""
_EMPTY, _EMPTY3 = np.zeros(0), np.zeros((0, 0, 0))
"""Placeholders for the kernel outputs a call does not ask for."""


def monomial_exponents(n_vars: int, degree: int) -> np.ndarray:
    """All exponent tuples of ``n_vars`` variables with total degree <= ``degree``, ordered by degree
    (constant first). Shape (n_terms, n_vars)."""
    terms = [e for total in range(degree + 1)
             for e in itertools.product(range(total + 1), repeat=n_vars) if sum(e) == total]
    return np.array(terms, dtype=int).reshape(len(terms), n_vars)


def monomials(x: np.ndarray, exponents: np.ndarray) -> np.ndarray:
    """Monomials prod_j x_j^e_tj at samples x (N, n_vars) -> (N, n_terms)."""
    return np.prod(x[:, None, :] ** exponents[None, :, :], axis=2)


@functools.lru_cache(maxsize=None)
def _derivative_maps(exponent_bytes: bytes, shape: tuple) -> tuple:
    """Where each coefficient of a basis (exponents of ``shape``, as bytes) lands in the first and second
    derivatives' coefficient matrices: (variable, term, source monomial, factor e_j) for the gradient and
    (variable, variable, term, source, e_j, lowered e_k) for the Hessian. Built once per basis."""
    exponents = np.frombuffer(exponent_bytes, dtype=int).reshape(shape)
    n_vars = shape[1]
    position = {tuple(e): t for t, e in enumerate(exponents)}

    def term(exponent) -> int:
        # A full total-degree basis holds every lowered exponent; a file with a pruned basis would not.
        try:
            return position[tuple(exponent)]
        except KeyError:
            raise ValueError(f'the monomial basis lacks the derivative term {tuple(exponent)}') from None

    grad, hess = [], []
    for source, e in enumerate(exponents):
        for j in range(n_vars):
            if e[j] == 0:
                continue
            lowered = e.copy()
            lowered[j] -= 1
            grad.append((j, term(lowered), source, e[j]))
            for k in range(n_vars):
                if lowered[k] == 0:
                    continue
                twice = lowered.copy()
                twice[k] -= 1
                hess.append((j, k, term(twice), source, e[j], lowered[k]))

    grad = np.array(grad, dtype=int).reshape(-1, 4)
    hess = np.array(hess, dtype=int).reshape(-1, 6)
    return ((grad[:, 0], grad[:, 1], grad[:, 2], grad[:, 3].astype(float)),
            (hess[:, 0], hess[:, 1], hess[:, 2], hess[:, 3], hess[:, 4].astype(float), hess[:, 5].astype(float)))


class _MusclePolynomial:
    """One muscle: l(x) = sum_t c_t prod_j x_j^e_tj over the crossed joints ``joint_indices``, with
    x = (theta - centre) * ``scale`` (``scale`` = 1 / half range, per crossed joint).

    The first and second derivatives of a polynomial are polynomials on the same monomials (each
    exponent lowered by one or two), so they are precomputed once, already in joint units (m/rad,
    m/rad^2), as coefficient matrices over the muscle's own monomial basis: one evaluation of the basis
    then gives the value (c . b), the gradient (G b) and the Hessian (H b) as matrix-vector products.
    This keeps the per-tick cost of the EKF linear in the number of terms, instead of one product over
    all terms per derivative.
    """

    def __init__(self, name, joint_indices, exponents, coefficients, scale):
        self.name = name
        self.joint_indices = np.asarray(joint_indices, dtype=int)
        n_vars = len(self.joint_indices)
        self.exponents = np.asarray(exponents, dtype=int).reshape(-1, n_vars)
        self.coefficients = np.asarray(coefficients, dtype=float)
        self.scale = np.asarray(scale, dtype=float)
        """1 / half range (1/rad) per crossed joint: d/dtheta = scale * d/dx."""
        max_power = int(self.exponents.max()) if self.exponents.size else 0
        self._powers = np.arange(max_power + 1)[None, :]
        self._variables = np.arange(n_vars)[None, :]
        self.hessian_index = np.ix_(self.joint_indices, self.joint_indices)
        """Where this muscle's Hessian goes in the (joints x joints) matrix."""
        self.derivative_maps = _derivative_maps(self.exponents.tobytes(), self.exponents.shape)
        """Where each coefficient lands in the derivatives (``_derivative_maps``), shared by every muscle of
        these monomials."""

    def sibling(self, coefficients) -> '_MusclePolynomial':
        """This muscle's joints, monomials and scaling with other ``coefficients``: no table is rebuilt (a
        learned model arrives ten times a second, docs/learning.md)."""
        other = object.__new__(_MusclePolynomial)
        other.__dict__.update({key: value for key, value in self.__dict__.items()
                               if key not in ('coefficients', '_gradient_matrix', '_hessian_matrix')})
        other.coefficients = np.asarray(coefficients, dtype=float)
        return other

    @functools.cached_property
    def _gradient_matrix(self) -> np.ndarray:
        """dl/dtheta's coefficients (m/rad) over the monomials, (vars, terms)."""
        (g_var, g_term, g_source, g_factor), _ = self.derivative_maps
        gradient = np.zeros((len(self.joint_indices), len(self.exponents)))
        # Each derivative coefficient comes from exactly one monomial: plain assignment, in the loop's
        # arithmetic (c e_j, then times the lowered exponent).
        gradient[g_var, g_term] = self.coefficients[g_source] * g_factor
        # d/dtheta = scale * d/dx: folded in here, not per tick.
        return gradient * self.scale[:, None]

    @functools.cached_property
    def _hessian_matrix(self) -> np.ndarray:
        """d2l/dtheta2's coefficients (m/rad^2) over the monomials, (vars, vars, terms)."""
        _, (h_var, h_var2, h_term, h_source, h_factor, h_factor2) = self.derivative_maps
        n_vars = len(self.joint_indices)
        hessian = np.zeros((n_vars, n_vars, len(self.exponents)))
        hessian[h_var, h_var2, h_term] = self.coefficients[h_source] * h_factor * h_factor2
        return hessian * np.outer(self.scale, self.scale)[:, :, None]

    def _basis(self, x: np.ndarray) -> np.ndarray:
        """The monomials at one scaled point x (n_vars,)."""
        return np.prod((x[:, None] ** self._powers)[self._variables, self.exponents], axis=1)

    def value(self, x: np.ndarray) -> float:
        """Length (m) at one scaled point x."""
        return float(self._basis(x) @ self.coefficients)

    def gradient(self, x: np.ndarray) -> np.ndarray:
        """dl/dtheta (m/rad) over the crossed joints at one scaled point x."""
        return self._gradient_matrix @ self._basis(x)

    def all_derivatives(self, x: np.ndarray):
        """(value, gradient, Hessian) at one scaled point, from one evaluation of the basis."""
        basis = self._basis(x)
        return float(basis @ self.coefficients), self._gradient_matrix @ basis, self._hessian_matrix @ basis


class _MuscleGroup:
    """Muscles that cross the same joints with the same monomials (the rotator cuff and the deltoids over the
    shoulder, the girdle muscles over the scapula, ...): one evaluation of their shared basis per tick,
    then one matrix product per derivative for the whole group. The per-tick cost is then one basis per
    group plus rows linear in the group's muscles, instead of one basis per muscle."""

    def __init__(self, rows, members):
        first = members[0]
        self.members = members
        self.rows = np.asarray(rows, dtype=int)
        """The members' positions in muscle order."""
        self.joint_indices = first.joint_indices
        self.exponents = first.exponents
        self.basis = first._basis
        self.coefficients = np.stack([m.coefficients for m in members])           # (muscles, terms)
        self.jacobian_index = np.ix_(self.rows, self.joint_indices)
        self.hessian_index = np.ix_(self.rows, self.joint_indices, self.joint_indices)
        (_, g_term, _, _), (_, _, h_term, _, _, _) = first.derivative_maps
        # The monomials any derivative coefficient lands on, by the basis alone (ordered by degree: those of
        # degree < d for the gradient, < d - 1 for the Hessian; 84 and 28 of the 210 of 6 joints at degree 4).
        self.gradient_terms = int(g_term.max()) + 1 if len(g_term) else 0
        self.hessian_terms = int(h_term.max()) + 1 if len(h_term) else 0

    @functools.cached_property
    def gradient(self) -> np.ndarray:
        return np.stack([m._gradient_matrix for m in self.members])                # (muscles, vars, terms)

    @functools.cached_property
    def hessian(self) -> np.ndarray:
        return np.stack([m._hessian_matrix for m in self.members])                 # (muscles, vars, vars, terms)


def _group_rows(muscles) -> list:
    """Rows of the muscles that share (crossed joints, monomials), groups in order of first appearance."""
    grouped = {}
    for row, m in enumerate(muscles):
        key = (tuple(m.joint_indices), m.exponents.shape, m.exponents.tobytes())
        grouped.setdefault(key, []).append(row)
    return list(grouped.values())


class MusclePolynomialModel:
    """Muscle lengths (m), muscle Jacobian (m/rad) and its derivative from per-muscle polynomials.

    Build it with :meth:`fit` (from a description's geometric model) or :meth:`load` (a YAML file written
    by :meth:`save`). ``fit_report`` holds the per-muscle held-out error: ``{muscle: {'rms': m, 'max': m}}``.
    """

    def __init__(self, model_name, joint_names, muscle_names, muscle_joints, exponents, coefficients,
                 centre, half_range, degree, fit_report=None, learned=None):
        self.model_name = model_name
        self.joint_names = list(joint_names)
        self.muscle_names = list(muscle_names)
        self.degree = int(degree)
        self.centre = np.asarray(centre, dtype=float)
        """Joint-range centres (rad), joint order."""
        self.half_range = np.asarray(half_range, dtype=float)
        """Joint-range half widths (rad), joint order."""
        self.fit_report = dict(fit_report or {})
        self.learned = None if learned is None else dict(learned)
        """None for polynomials of the geometric model; for a model learned on the robot
        (aic_estimator.model_learning) what was learned besides the coefficients: ``stretch_compliance``
        (m/N per muscle, the wire's stretch as the encoder sees it), ``version``, ``frames``, ..."""
        index = {name: i for i, name in enumerate(self.joint_names)}
        self.muscle_joints = [list(j) for j in muscle_joints]
        self._muscles = []
        for name, joints, e, c in zip(self.muscle_names, self.muscle_joints, exponents, coefficients):
            idx = [index[j] for j in joints]
            self._muscles.append(_MusclePolynomial(name, idx, e, c, 1.0 / self.half_range[idx]))
        self._group_rows = _group_rows(self._muscles)
        self._family = {'layout': None, 'subsets': {}}
        """Shared by this model and every model of its muscles, joints and monomials (``with_coefficients``):
        the packing layout and the subsets' templates, built once for all of them."""
        self._packed = None

    def _sibling(self, coefficients, learned) -> 'MusclePolynomialModel':
        """This model with other ``coefficients`` (one array per muscle, shapes checked by the caller) and
        ``learned``: the muscles' tables, the grouping, the packing layout and the subsets' templates are
        this model's (a swap of a learned arm model cost 4 ms of the tick thread in each of the EKF and the
        AIC when they were rebuilt, docs/notebook.md, "From docs/learning.md")."""
        other = object.__new__(MusclePolynomialModel)
        other.__dict__.update({key: value for key, value in self.__dict__.items()
                               if key not in ('_muscles', 'learned', '_groups', '_packed')})
        other.learned = None if learned is None else dict(learned)
        other._muscles = [m.sibling(c) for m, c in zip(self._muscles, coefficients)]
        other._packed = None
        return other

    @functools.cached_property
    def _groups(self) -> list:
        """The muscles grouped by (crossed joints, monomials) (``_MuscleGroup``), built at first use."""
        return [_MuscleGroup(rows, [self._muscles[r] for r in rows]) for rows in self._group_rows]

    # --- evaluation -------------------------------------------------------------------------------
    def _scaled(self, q) -> np.ndarray:
        q = np.asarray(q, dtype=float)
        if q.shape != (len(self.joint_names),):
            raise ValueError(f'expected {len(self.joint_names)} joint angles, got shape {q.shape}')
        return (q - self.centre) / self.half_range

    def lengths(self, q) -> np.ndarray:
        """Muscle lengths (m) at joint angles ``q`` (rad), muscle order."""
        x = self._scaled(q)
        lengths = np.empty(len(self._muscles))
        for g in self._groups:
            lengths[g.rows] = g.coefficients @ g.basis(x[g.joint_indices])
        return lengths

    def lengths_batch(self, q_samples) -> np.ndarray:
        """Muscle lengths (m) for samples (N, n_joints) -> (N, n_muscles)."""
        return self.lengths_from_basis(self.batch_basis(q_samples))

    def batch_basis(self, q_samples) -> list:
        """Per muscle, its monomials at samples (N, n_joints): (N, n_terms) each. They depend on the
        monomials and the scaling only, so they serve every model of the same basis (``with_coefficients``):
        computing them is most of ``lengths_batch``'s cost (1 ms per arm muscle at 64 samples)."""
        x = (np.asarray(q_samples, dtype=float) - self.centre) / self.half_range
        return [monomials(x[:, m.joint_indices], m.exponents) for m in self._muscles]

    def lengths_from_basis(self, basis) -> np.ndarray:
        """Muscle lengths (m), (N, n_muscles), from ``batch_basis`` of this model's basis."""
        return np.stack([b @ m.coefficients for b, m in zip(basis, self._muscles)], axis=1)

    def jacobian(self, q) -> np.ndarray:
        """G = dl/dtheta (m/rad), muscles x joints: the analytic derivative of the polynomials; zero in the
        columns of joints a muscle does not cross. Compiled (polynomial_kernel); ``jacobian_reference`` is the
        numpy version it is tested against, with the same result bit for bit."""
        q = self._checked(q)
        jac = np.zeros((len(self._muscles), len(self.joint_names)))
        polynomial_kernel.evaluate(self.packed(), q, _EMPTY, jac, _EMPTY3,
                                   polynomial_kernel.JACOBIAN)
        return jac

    def jacobian_reference(self, q) -> np.ndarray:
        """``jacobian`` in numpy, group by group."""
        x = self._scaled(q)
        jac = np.zeros((len(self._muscles), len(self.joint_names)))
        for g in self._groups:
            jac[g.jacobian_index] = g.gradient @ g.basis(x[g.joint_indices])
        return jac

    def hessians(self, q) -> np.ndarray:
        """d2l/dtheta2 (m/rad^2), shape (muscles, joints, joints)."""
        return self.evaluate(q)[2]

    def evaluate(self, q):
        """(lengths (m), Jacobian (m/rad), Hessians (m/rad^2)) at ``q`` from one evaluation of each muscle's
        monomials: what the EKF needs every tick. Compiled (polynomial_kernel); ``evaluate_reference`` is the
        numpy version."""
        q = self._checked(q)
        n = len(self.joint_names)
        lengths = np.empty(len(self._muscles))
        jac = np.zeros((len(self._muscles), n))
        hess = np.zeros((len(self._muscles), n, n))
        polynomial_kernel.evaluate(self.packed(), q, lengths, jac, hess,
                                   polynomial_kernel.LENGTHS | polynomial_kernel.JACOBIAN
                                   | polynomial_kernel.HESSIANS)
        return lengths, jac, hess

    def evaluate_reference(self, q):
        """``evaluate`` in numpy, group by group (the reference of the compiled kernel)."""
        x = self._scaled(q)
        n = len(self.joint_names)
        lengths = np.empty(len(self._muscles))
        jac = np.zeros((len(self._muscles), n))
        hess = np.zeros((len(self._muscles), n, n))
        for g in self._groups:
            basis = g.basis(x[g.joint_indices])
            lengths[g.rows] = g.coefficients @ basis
            jac[g.jacobian_index] = g.gradient @ basis
            hess[g.hessian_index] = g.hessian @ basis
        return lengths, jac, hess

    def packed(self) -> tuple:
        """The model as polynomial_kernel's flat arrays, built at the first call and kept: the layout once per
        family of models (``_family``), then only the coefficient arrays per model (``PackLayout``)."""
        if self._packed is None:
            if self._family['layout'] is None:
                self._family['layout'] = polynomial_kernel.PackLayout(self)
            self._packed = self._family['layout'].pack([m.coefficients for m in self._muscles])
        return self._packed

    def _checked(self, q) -> np.ndarray:
        # The kernel scales the angles itself, with the operations of _scaled. A read-only array (a decoded
        # message's view) is copied: numba compiles a kernel per array flag, and the set-up compiles the
        # writable one (scripts/warm_kernels.py).
        q = np.ascontiguousarray(q, dtype=float)
        if not q.flags.writeable:
            q = q.copy()
        if q.shape != (len(self.joint_names),):
            raise ValueError(f'expected {len(self.joint_names)} joint angles, got shape {q.shape}')
        return q

    def stretch_compliance(self) -> np.ndarray:
        """m/N per muscle: how much the encoder's length falls short of the polynomial per newton above T_bias
        (the wire's stretch; ``learned['stretch_compliance']``), zeros for the geometric model's polynomials."""
        values = (self.learned or {}).get('stretch_compliance')
        return np.zeros(len(self.muscle_names)) if values is None else np.asarray(values, dtype=float)

    def with_coefficients(self, coefficients, learned) -> 'MusclePolynomialModel':
        """This model's muscles, joints and monomials with other ``coefficients`` (one array per muscle) and
        ``learned`` (what a learned model carries besides, see ``learned``)."""
        if len(coefficients) != len(self._muscles):
            raise ValueError(f'{len(coefficients)} coefficient arrays for {len(self._muscles)} muscles')
        for muscle, c in zip(self._muscles, coefficients):
            if np.shape(c) != muscle.coefficients.shape:
                raise ValueError(f'{muscle.name}: {np.size(c)} coefficients for {len(muscle.coefficients)} monomials')
        return self._sibling(coefficients, learned)

    def subset(self, joint_indices, muscle_indices) -> 'MusclePolynomialModel':
        """The model of some muscles over some joints (a muscle group: RobotDescription.muscle_groups), its
        vectors in the order of the indices given. Every chosen muscle's joints must be among the chosen
        joints."""
        joint_indices, muscle_indices = list(joint_indices), list(muscle_indices)
        joints = [self.joint_names[j] for j in joint_indices]
        for i in muscle_indices:
            missing = set(self.muscle_joints[i]) - set(joints)
            if missing:
                raise ValueError(f'{self.muscle_names[i]} crosses {sorted(missing)}, outside the subset')
        learned = None
        if self.learned is not None:
            learned = dict(self.learned)
            if 'stretch_compliance' in learned:
                learned['stretch_compliance'] = [learned['stretch_compliance'][i] for i in muscle_indices]
        chosen = [self._muscles[i] for i in muscle_indices]
        key = (tuple(joint_indices), tuple(muscle_indices))
        template = self._family['subsets'].get(key)
        if template is not None:
            return template._sibling([m.coefficients for m in chosen], learned)
        report = {self.muscle_names[i]: self.fit_report[self.muscle_names[i]] for i in muscle_indices
                  if self.muscle_names[i] in self.fit_report}
        subset = MusclePolynomialModel(self.model_name, joints, [m.name for m in chosen],
                                       [self.muscle_joints[i] for i in muscle_indices],
                                       [m.exponents for m in chosen], [m.coefficients for m in chosen],
                                       self.centre[joint_indices], self.half_range[joint_indices], self.degree,
                                       report, learned)
        self._family['subsets'][key] = subset
        return subset

    # --- fitting ----------------------------------------------------------------------------------
    @classmethod
    def fit(cls, description, degree: int = 4, samples: int = 2000, seed: int = 0,
            held_out: int = None) -> 'MusclePolynomialModel':
        """Least-squares fit to the straight-segment geometric model of ``description`` (a
        RobotDescription or a model name). Fit samples: ``samples`` uniform random postures inside the joint
        ranges (``numpy.random.default_rng(seed)``) plus the corners of the range box (when there are at
        most 12 joints), per muscle group (RobotDescription.muscle_groups). ``held_out`` further random
        postures (default max(200, samples // 4)) measure the error stored in ``fit_report``."""
        if isinstance(description, str):
            description = load_description(description)
        if degree < 0:
            raise ValueError('degree must be >= 0')
        geometric = GeometricModel(description)
        lower, upper = description.joint_lower, description.joint_upper
        centre, half_range = (upper + lower) / 2.0, (upper - lower) / 2.0
        index = description.joint_index()
        held_out = max(200, int(samples) // 4) if held_out is None else int(held_out)
        exponents, coefficients = [None] * len(description.muscles), [None] * len(description.muscles)
        errors = {}
        # Each muscle group is sampled over its own joints only (the others do not change its muscles'
        # lengths), with the corners of its range box, so that a group's fit does not depend on the size of
        # the whole robot.
        for joints, rows in description.muscle_groups():
            if not len(rows):
                continue
            n = len(joints)
            rng = np.random.default_rng(seed)
            q_fit = rng.uniform(lower[joints], upper[joints], size=(int(samples), n))
            if n <= 12:
                corners = np.array(list(itertools.product(*zip(lower[joints], upper[joints])))).reshape(-1, n)
                q_fit = np.vstack([q_fit, corners])
            q_test = rng.uniform(lower[joints], upper[joints], size=(held_out, n))
            posture = description.calibration_vector()

            def group_lengths(q_group, posture=posture, joints=joints, rows=rows):
                full = np.tile(posture, (len(q_group), 1))
                full[:, joints] = q_group
                return np.array([geometric.muscle_lengths(q, rows) for q in full])

            l_fit, l_test = group_lengths(q_fit), group_lengths(q_test)
            x_fit = (q_fit - centre[joints]) / half_range[joints]
            x_test = (q_test - centre[joints]) / half_range[joints]
            position = {j: k for k, j in enumerate(joints)}
            for column, i in enumerate(rows):
                muscle = description.muscles[i]
                idx = [position[index[j]] for j in muscle.joints]
                e = monomial_exponents(len(idx), degree)
                design = monomials(x_fit[:, idx], e)
                if design.shape[0] < design.shape[1]:
                    raise ValueError(f'{muscle.name}: {design.shape[0]} samples for {design.shape[1]} terms')
                c, *_ = np.linalg.lstsq(design, l_fit[:, column], rcond=None)
                exponents[i], coefficients[i] = e, c
                errors[muscle.name] = monomials(x_test[:, idx], e) @ c - l_test[:, column]
        muscle_joints = [list(m.joints) for m in description.muscles]
        model = cls(description.name, description.joint_names, description.muscle_names, muscle_joints,
                    exponents, coefficients, centre, half_range, degree)
        model.fit_report = {name: {'rms': float(np.sqrt(np.mean(errors[name] ** 2))),
                                   'max': float(np.max(np.abs(errors[name])))} for name in model.muscle_names}
        model.fit_report['_held_out_samples'] = held_out
        return model

    def check_matches(self, description: RobotDescription, postures: int = 64, seed: int = 0) -> None:
        """Raise ValueError unless this model's joints, muscles and per-muscle joints equal the
        description's and its lengths agree with the geometric model at ``postures`` random postures
        within twice the recorded fit error plus STALE_FILE_MARGIN (a polynomial file must belong to the
        running robot model, and to its current routes)."""
        if self.joint_names != description.joint_names:
            raise ValueError(f'polynomial joints {self.joint_names} != description {description.joint_names}')
        if self.muscle_names != description.muscle_names:
            raise ValueError(f'polynomial muscles {self.muscle_names} != description {description.muscle_names}')
        for name, joints, muscle in zip(self.muscle_names, self.muscle_joints, description.muscles):
            if list(joints) != list(muscle.joints):
                raise ValueError(f'{name}: polynomial joints {joints} != description {list(muscle.joints)}')
        if self.learned is not None:
            # A learned model is meant to differ from the geometric model (by up to the actual robot's error):
            # the learner checked its lengths before saving it (model_learning.check_model).
            return
        # A file fitted before a route changed still has the right names; its lengths give it away.
        geometric = GeometricModel(description)
        q = np.random.default_rng(seed).uniform(description.joint_lower, description.joint_upper,
                                                size=(postures, len(self.joint_names)))
        truth = np.array([geometric.muscle_lengths(posture) for posture in q])
        error = np.abs(self.lengths_batch(q) - truth).max(axis=0)
        for name, worst in zip(self.muscle_names, error):
            fitted = self.fit_report.get(name, {}).get('max', 0.0)
            if worst > 2.0 * fitted + STALE_FILE_MARGIN:
                raise ValueError(f'{name}: the polynomial is {worst * 1e3:.1f} mm off the geometric model at a '
                                 f'random posture (its fit: {fitted * 1e3:.1f} mm at most); the file is older '
                                 'than the description: refit it with fit_muscle_polynomials')

    # --- files ------------------------------------------------------------------------------------
    def to_dict(self) -> dict:
        return {
            'format_version': FORMAT_VERSION,
            'model': self.model_name,
            'degree': self.degree,
            'joint_names': list(self.joint_names),
            'scaling': {'centre': self.centre.tolist(), 'half_range': self.half_range.tolist(),
                        'note': 'x = (theta - centre) / half_range, per joint in joint_names order'},
            'muscles': [{'name': m.name, 'joints': list(joints), 'exponents': m.exponents.tolist(),
                         'coefficients': m.coefficients.tolist()}
                        for m, joints in zip(self._muscles, self.muscle_joints)],
            'fit_report': {'unit': 'm', **self.fit_report},
            **({} if self.learned is None else {'learned': self.learned}),
        }

    def save(self, path) -> None:
        """Write the model as YAML (model name, joint order, scaling, per-muscle joints, exponents,
        coefficients, fit report)."""
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        source = 'fitted to the geometric model' if self.learned is None else 'learned on the robot (issue 17)'
        header = (f'# Muscle length polynomials of model {self.model_name!r} (degree {self.degree}), {source}.\n'
                  '# Lengths in m, angles in rad; written by MusclePolynomialModel.save.\n')
        path.write_text(header + yaml.safe_dump(self.to_dict(), sort_keys=False, default_flow_style=None))

    @classmethod
    def from_dict(cls, data: dict) -> 'MusclePolynomialModel':
        if data.get('format_version') != FORMAT_VERSION:
            raise ValueError(f'unsupported polynomial file format {data.get("format_version")!r}')
        report = {k: v for k, v in data.get('fit_report', {}).items() if k != 'unit'}
        muscles = data['muscles']
        return cls(data['model'], data['joint_names'], [m['name'] for m in muscles],
                   [m['joints'] for m in muscles], [m['exponents'] for m in muscles],
                   [m['coefficients'] for m in muscles], data['scaling']['centre'],
                   data['scaling']['half_range'], data['degree'], report, data.get('learned'))

    @classmethod
    def load(cls, path) -> 'MusclePolynomialModel':
        return cls.from_dict(yaml.safe_load(Path(path).read_text()))


def load_or_fit(description: RobotDescription, path: str = '', degree: int = 4, samples: int = 2000,
                seed: int = 0) -> MusclePolynomialModel:
    """The polynomial model a node uses: loaded from ``path`` (checked against ``description``), or, when
    ``path`` is empty, fitted at start-up from the description's geometric model."""
    if path:
        model = MusclePolynomialModel.load(path)
        model.check_matches(description)
        return model
    return MusclePolynomialModel.fit(description, degree, samples, seed)
