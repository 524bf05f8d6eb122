"""Online learning of the actual robot's muscle-length map (issue 17; Kawaharazuka et al., RA-L 2018, did it with
a network on Kengoro). No rclpy.

What is learned. The encoder of a muscle module reads the wire paid out by its pulley, calibrated to the
geometric model's length at the calibration posture (kengoro_sim.muscle_module). With the actual route's
length f(theta) and a wire of stiffness k, in the quasi-static limit

    l_encoder = f(theta) - (T - T_bias) / k

(the wire stretches by T / k, and calibration took place at T_bias). The model here keeps the polynomials'
form and learns, per muscle i,

    f_i(theta) = p_i(theta) + d_i(theta),     d_i = sum_t a_it b_t(x),  degree <= ``correction_degree``
                                              (the polynomial's degree for a one-joint muscle)
    l_encoder_i = f_i(theta) - kappa_i (T_i - T_bias)

with p_i the start polynomial (fitted to the geometric model, or a learned file), b_t the monomials of the
scaled angles x of the joints the muscle crosses (as the polynomial's own, kengoro_description
muscle_polynomial), and kappa_i (m/N) the wire's compliance as the encoder sees it. The learned model is
again a MusclePolynomialModel (the correction is added to the polynomial's lowest monomials, which come
first in its basis) plus ``learned['stretch_compliance']``: every consumer evaluates it with the code it
already has, the numba kernel included, and a file of it starts any node through ``polynomial_file``.

Why this model and not a network: the error of the actual robot is smooth in the angles (wraps, guides, a
shifted centre of rotation, offsets of the attachments: docs/arm_model.md), and a low-degree correction over a
muscle's own joints fits it (over the arm's whole workspace: 11 % of the RMS error left by a quadratic, 5 % by a
cubic; a quadratic extrapolates better from the part a robot's own motion covers: ``CORRECTION_DEGREE``) with
at most 28 coefficients per muscle; the problem is then linear in its unknowns, so the fit is one
regularised least-squares solve of the accumulated normal equations (the batch form of recursive least
squares: the same answer, exact, whatever the order of the samples), with no learning rate, no local
minima and a cost that does not grow with the data. The prior, on the correction's values over the whole
joint ranges (``correction_prior_precision``), pulls what the data do not determine to the geometric model,
so postures the robot did not visit keep nearly the geometric model's answer instead of a polynomial's (or a
network's) arbitrary extrapolation; the muscle Jacobian stays the analytic derivative.

Samples: a vision frame (joint angles of the observed joints) paired with the muscle states of the same
tick. A muscle learns only from frames that observed every joint it crosses. The newest
``held_out_samples`` frames are kept out of the fit: a candidate muscle is accepted only if its RMS error on
them is not above the model in force (``propose``), and only if the whole candidate gives finite lengths in
(0, ``max_length``] and within ``max_correction`` of the start model at every check posture. Frames leave
the held-out window into the normal equations, oldest first.
"""

import numpy as np

from kengoro_description.muscle_polynomial import MusclePolynomialModel, monomial_exponents, monomials

CORRECTION_DEGREE = 2
"""Total degree of the learned correction. Fitted over the arm's whole workspace a cubic would leave 5 % of the
RMS model error (degree 2: 11 %, 4: 3 %), but a robot's own motion covers only part of it (the arm's girdle
joints move together), and off the data a cubic's extra terms are poorly determined. Measured on two recorded
5-minute learning runs of different trajectories, replayed through this learner (docs/notebook.md, "From
docs/learning.md"): length_error_ratio 0.454 / 0.283 / 0.404 for degree 1 / 2 / 3 on the first, 0.338 (2) against
0.625 (3) on the second. A muscle that crosses one joint takes the start polynomial's degree instead
(``MuscleMapLearner.degrees``): there the data cover the whole domain, and the quadratic left the triceps at
1.8 mm RMS against the cubic's 0.2 (0.279 and 0.336 on the two runs with it)."""
CORRECTION_PRIOR = 0.02
"""m: prior standard deviation of the correction's value at a posture of the joint ranges (the arm's designed
errors reach 53 mm, their RMS per muscle is 1-25 mm: docs/arm_model.md)."""
COMPLIANCE_PRIOR = 5e-5
"""m/N: prior standard deviation of the compliance (the arm's wires: rest length / (E A) = 0.5-2.7e-5 m/N)."""
SAMPLE_NOISE = 1e-3
"""m: the residual a sample has (vision's angle noise through the moment arms, encoder, friction)."""
HELD_OUT_SAMPLES = 150
"""Newest frames kept out of the fit to judge a candidate: 5 s of a 30 Hz camera."""
MIN_HELD_OUT = 30
"""A muscle with fewer held-out frames that observed it is not updated (its candidate cannot be judged)."""


def correction_prior_precision(exponents) -> np.ndarray:
    """Precision (in units of 1 / prior variance) of the prior on a correction d(x) = sum_t a_t b_t(x) with
    monomials ``exponents`` (terms, vars): the one under which d's mean square over the joint ranges (x
    uniform on [-1, 1]^vars, the polynomials' scaled box) is the prior variance, whatever the direction in
    function space: t G, with G_st = E[b_s b_t] the monomials' Gram matrix over the box, exact
    (E[x^n] = 1 / (n + 1) for even n, 0 for odd) and t the number of terms (then E_a[d(x)^2] averages to
    tr(G^-1 G) / t = 1).

    Why over the box and not per coefficient: the learning motion covers a part of the ranges (on the arm the
    girdle's three joints moved together, correlation 0.74-0.84), and the correction is determined there only.
    Elsewhere the posterior is what the prior says. A prior per coefficient (a ridge) left the girdle muscles'
    cubic corrections large off the visited postures, since the monomials are far from orthogonal on the box;
    this one keeps a correction the data do not ask for small everywhere in the ranges (docs/notebook.md,
    "From docs/learning.md"; measured on a recorded learning run: 1.17 -> 0.61 of the geometric model's RMS
    error in the box of the learning postures)."""
    exponents = np.asarray(exponents, dtype=int)
    total = exponents[:, None, :] + exponents[None, :, :]
    moments = np.where(total % 2 == 0, 1.0 / (total + 1.0), 0.0)
    return len(exponents) * np.prod(moments, axis=2)


class ModelRefused(ValueError):
    """A model that must not reach the controllers (non-finite, out of range)."""


class PostureBases:
    """The monomials of every muscle of a polynomial model at fixed postures, evaluated once: a model on the
    same monomials then gives its lengths there with one matrix product per muscle (as ``lengths_batch``
    computes them, bit for bit)."""

    def __init__(self, matrices):
        self.matrices = list(matrices)
        """Per muscle, (postures, terms)."""

    @classmethod
    def at(cls, model: MusclePolynomialModel, postures) -> 'PostureBases':
        x = (np.atleast_2d(np.asarray(postures, dtype=float)) - model.centre) / model.half_range
        return cls(monomials(x[:, m.joint_indices], m.exponents) for m in model._muscles)

    def lengths(self, model: MusclePolynomialModel) -> np.ndarray:
        """(postures, muscles) lengths (m) of ``model``."""
        return np.stack([b @ m.coefficients for b, m in zip(self.matrices, model._muscles)], axis=1)


def check_model(model: MusclePolynomialModel, reference: MusclePolynomialModel, postures, max_length: float,
                max_correction: float, near_postures=None) -> None:
    """Raise ModelRefused unless ``model`` has finite coefficients and compliances, finite lengths in
    (0, ``max_length``] m at every posture of ``postures`` and within ``max_correction`` m of ``reference``
    at every posture of ``near_postures`` (default ``postures``): where the data were, a larger correction
    than the robot's designed error is a fault, not a finding; far from them a polynomial's extrapolation
    may be large, and only the range check applies. Postures as arrays (rad) or PostureBases."""
    for coefficients in (m.coefficients for m in model._muscles):
        if not np.all(np.isfinite(coefficients)):
            raise ModelRefused('non-finite polynomial coefficients')
    compliance = stretch_compliance(model)
    if not np.all(np.isfinite(compliance)) or np.any(compliance < 0.0):
        raise ModelRefused('non-finite or negative stretch compliance')
    bases = postures if isinstance(postures, PostureBases) else PostureBases.at(model, postures)
    lengths = bases.lengths(model)
    if not np.all(np.isfinite(lengths)):
        raise ModelRefused('non-finite lengths')
    low, high = lengths.min(axis=0), lengths.max(axis=0)
    worst = int(np.argmin(low)) if low.min() <= 0.0 else int(np.argmax(high))
    if low.min() <= 0.0 or high.max() > max_length:
        raise ModelRefused(f'{model.muscle_names[worst]}: lengths {low[worst]:.4f}..{high[worst]:.4f} m outside '
                           f'(0, {max_length}]')
    near = bases if near_postures is None else near_postures
    near = near if isinstance(near, PostureBases) else PostureBases.at(model, near)
    deviation = np.abs(near.lengths(model) - near.lengths(reference)).max(axis=0)
    if deviation.max() > max_correction:
        worst = int(np.argmax(deviation))
        raise ModelRefused(f'{model.muscle_names[worst]}: {deviation[worst] * 1e3:.1f} mm from the start model '
                           f'(at most {max_correction * 1e3:.0f} mm)')


def stretch_compliance(model: MusclePolynomialModel) -> np.ndarray:
    """The model's compliance kappa (m/N) per muscle: zeros for a geometric model."""
    return model.stretch_compliance()


def unstretched_lengths(model: MusclePolynomialModel, lengths, tensions, bias_tension: float) -> np.ndarray:
    """Encoder lengths (m) with the wires' stretch under ``tensions`` (N) taken out: l + kappa (T - T_bias),
    what the model's polynomial predicts from the angles."""
    return np.asarray(lengths, dtype=float) + stretch_compliance(model) * (np.asarray(tensions, dtype=float)
                                                                           - bias_tension)


def with_correction(base: MusclePolynomialModel, corrections: list, compliance: np.ndarray, info: dict):
    """``base`` with ``corrections[i]`` (coefficients of its lowest monomials, or None) added to muscle i's
    polynomial and ``compliance`` (m/N) as its stretch compliance; ``info`` goes into ``learned``."""
    coefficients = []
    for muscle, correction in zip(base._muscles, corrections):
        c = muscle.coefficients.copy()
        if correction is not None:
            c[:len(correction)] += correction
        coefficients.append(c)
    return base.with_coefficients(coefficients, {**info, 'stretch_compliance': [float(v) for v in compliance]})


class MuscleMapLearner:
    """Regularised least squares of the correction and the compliance, per muscle, over every frame seen.

    ``start``: the MusclePolynomialModel to correct (its ``learned`` compliance, if any, is the start of
    kappa). ``bias_tension`` (N): T_bias, the tension of the calibration. ``check_postures`` (N, joints, rad):
    where a candidate's lengths must lie in (0, ``max_length``] (``check_model``, best the whole joint range).
    Where the data were (the held-out frames and a thinned sample of the older ones, up to ``VISITED_KEPT``)
    it must stay within ``max_correction`` of the start model.

    Each frame's monomials are evaluated once, when it arrives: the fit, the held-out errors of any model and
    the checks are then matrix products (a decision costs milliseconds, not a re-evaluation of every
    polynomial at every frame).
    """

    VISITED_KEPT = 600

    def __init__(self, start: MusclePolynomialModel, bias_tension: float, check_postures, max_length: float = 2.0,
                 max_correction: float = 0.1, correction_degree: int = CORRECTION_DEGREE,
                 correction_prior: float = CORRECTION_PRIOR, compliance_prior: float = COMPLIANCE_PRIOR,
                 sample_noise: float = SAMPLE_NOISE, held_out_samples: int = HELD_OUT_SAMPLES,
                 min_held_out: int = MIN_HELD_OUT):
        if correction_degree < 0 or correction_degree > start.degree:
            raise ValueError(f'correction_degree must be in [0, {start.degree}] (the polynomial\'s degree)')
        if min(correction_prior, compliance_prior, sample_noise) <= 0.0:
            raise ValueError('priors and sample noise must be positive')
        self.start = start
        self.current = start
        self.bias_tension = float(bias_tension)
        self.check_bases = PostureBases.at(start, check_postures)
        self.max_length, self.max_correction = float(max_length), float(max_correction)
        self.held_out_samples, self.min_held_out = int(held_out_samples), int(min_held_out)
        self.start_compliance = stretch_compliance(start)
        self._terms, self._normal, self._rhs, self._prior = [], [], [], []
        self.degrees = []
        """The correction's degree per muscle: ``correction_degree``, or the start polynomial's own for a muscle
        that crosses one joint (any motion of that joint covers its whole domain, the joint's range, so the
        reason for a low degree, extrapolation off the data, does not apply)."""
        for muscle, joints in zip(start._muscles, start.muscle_joints):
            degree = start.degree if len(joints) == 1 else correction_degree
            self.degrees.append(degree)
            e = monomial_exponents(len(joints), degree)
            if not np.array_equal(muscle.exponents[:len(e)], e):
                raise ValueError(f'{muscle.name}: the polynomial\'s basis does not start with the monomials of '
                                 f'degree <= {degree}')
            self._terms.append(len(e))
            p = len(e) + 1                                            # correction terms, then kappa
            self._normal.append(np.zeros((p, p)))
            self._rhs.append(np.zeros(p))
            # Gaussian priors, as (noise / prior std)^2 times their precision in the normal equations: on the
            # correction as a function (correction_prior_precision), on kappa as a number.
            prior = np.zeros((p, p))
            prior[:-1, :-1] = (sample_noise / correction_prior) ** 2 * correction_prior_precision(e)
            prior[-1, -1] = (sample_noise / compliance_prior) ** 2
            self._prior.append(prior)
        # The held-out frames in ring buffers (their order does not matter to an RMS), the thinned sample of
        # the older ones in arrays: per muscle the monomials, and the frame's usable flags, lengths, tensions.
        m, k = len(start.muscle_names), self.held_out_samples
        self._held = [np.zeros((k, len(mu.coefficients))) for mu in start._muscles]
        self._held_usable = np.zeros((k, m), dtype=bool)
        self._held_lengths, self._held_tensions = np.zeros((k, m)), np.zeros((k, m))
        self._held_count, self._held_next = 0, 0
        self._visited = [np.zeros((self.VISITED_KEPT, len(mu.coefficients))) for mu in start._muscles]
        self._visited_rows, self._visited_stride, self._visited_count = 0, 1, 0
        self.samples_fitted = np.zeros(len(start.muscle_names), dtype=int)
        """Per muscle, the frames in its normal equations."""
        self.frames = 0
        self.version = 0
        """Accepted models so far (0: the start model is in force)."""
        self.last_report = {}

    # --- samples ----------------------------------------------------------------------------------
    def add_frame(self, angles, observed, lengths, tensions) -> None:
        """One vision frame: ``angles`` (rad, joint order; only entries with ``observed`` True are used),
        with the encoder ``lengths`` (m) and load-cell ``tensions`` (N) of the frame's tick."""
        angles = np.asarray(angles, dtype=float)
        observed = np.asarray(observed, dtype=bool)
        lengths, tensions = np.asarray(lengths, dtype=float), np.asarray(tensions, dtype=float)
        if not (np.all(np.isfinite(angles[observed])) and np.all(np.isfinite(lengths))
                and np.all(np.isfinite(tensions))):
            return
        usable = np.array([observed[m.joint_indices].all() for m in self.start._muscles])
        # A joint not observed stands at its range's centre: only muscles that do not cross it use the frame.
        x = (np.where(observed, angles, self.start.centre) - self.start.centre) / self.start.half_range
        rows = [m._basis(x[m.joint_indices]) for m in self.start._muscles]
        slot = self._held_next
        if self._held_count == self.held_out_samples:
            # The oldest held-out frame leaves for the fit.
            self._fit_in([h[slot] for h in self._held], self._held_usable[slot], self._held_lengths[slot],
                         self._held_tensions[slot])
        for h, row in zip(self._held, rows):
            h[slot] = row
        self._held_usable[slot], self._held_lengths[slot], self._held_tensions[slot] = usable, lengths, tensions
        self._held_next = (slot + 1) % self.held_out_samples
        self._held_count = min(self._held_count + 1, self.held_out_samples)
        self.frames += 1

    def _fit_in(self, rows, usable, lengths, tensions) -> None:
        for i in np.nonzero(usable)[0]:
            stretch = tensions[i] - self.bias_tension
            phi = np.append(rows[i][:self._terms[i]], -stretch)
            # What the correction and the compliance explain: the encoder length minus the start model's.
            target = lengths[i] - rows[i] @ self.start._muscles[i].coefficients + self.start_compliance[i] * stretch
            self._normal[i] += np.outer(phi, phi)
            self._rhs[i] += phi * target
            self.samples_fitted[i] += 1
        # A deterministic thinned sample of where the data were: every stride-th frame, the stride doubling
        # (and every other kept frame dropped) when full.
        if self._visited_count % self._visited_stride == 0:
            if self._visited_rows == self.VISITED_KEPT:
                half = self.VISITED_KEPT // 2
                for v in self._visited:
                    v[:half] = v[:self.VISITED_KEPT:2].copy()
                self._visited_rows, self._visited_stride = half, self._visited_stride * 2
            if self._visited_count % self._visited_stride == 0:
                for v, row in zip(self._visited, rows):
                    v[self._visited_rows] = row
                self._visited_rows += 1
        self._visited_count += 1

    # --- candidates -------------------------------------------------------------------------------
    def solve(self):
        """(corrections per muscle, compliance per muscle m/N) of the normal equations so far; a muscle without
        samples gets None and its start compliance."""
        corrections, compliance = [], self.start_compliance.copy()
        for i in range(len(self._normal)):
            if self.samples_fitted[i] == 0:
                corrections.append(None)
                continue
            system = self._normal[i] + self._prior[i]
            beta = np.linalg.solve(system, self._rhs[i])
            if self.start_compliance[i] + beta[-1] < 0.0:
                # A wire does not shorten under load: the bound kappa >= 0 is active, kappa = 0 (the change
                # -kappa_start), and the correction is the least-squares answer given it.
                fixed = -self.start_compliance[i]
                beta = np.append(np.linalg.solve(system[:-1, :-1], self._rhs[i][:-1] - system[:-1, -1] * fixed),
                                 fixed)
            corrections.append(beta[:-1])
            compliance[i] = self.start_compliance[i] + beta[-1]
        return corrections, compliance

    def near_bases(self) -> PostureBases:
        """The monomials where the data were: the held-out frames and the thinned older ones."""
        return PostureBases(np.vstack([v[:self._visited_rows], h[:self._held_count]])
                            for v, h in zip(self._visited, self._held))

    def held_out_errors(self, model: MusclePolynomialModel) -> tuple:
        """(RMS error (m) per muscle of ``model`` on the held-out frames that observed it, frame count per
        muscle): encoder length against the model's length with the stretch of the frame's tension."""
        m, n = len(model.muscle_names), self._held_count
        if not n:
            return np.full(m, np.nan), np.zeros(m, dtype=int)
        bases = PostureBases(h[:n] for h in self._held)
        usable, lengths, tensions = self._held_usable[:n], self._held_lengths[:n], self._held_tensions[:n]
        predicted = bases.lengths(model) - stretch_compliance(model) * (tensions - self.bias_tension)
        squared = np.where(usable, (predicted - lengths) ** 2, 0.0)
        counts = usable.sum(axis=0)
        with np.errstate(invalid='ignore', divide='ignore'):
            rms = np.sqrt(squared.sum(axis=0) / counts)
        return rms, counts

    def propose(self):
        """Fit, judge and return the model to put in force, or None to keep the current one. A muscle's
        candidate replaces its current polynomial only if it is not worse on the held-out frames (and at least
        ``min_held_out`` of them observed it) and its own lengths pass the range checks of ``check_model``;
        the whole result must pass ``check_model``. ``last_report``
        says what was decided and why."""
        corrections, compliance = self.solve()
        candidate = with_correction(self.start, corrections, compliance, {})
        cand_rms, counts = self.held_out_errors(candidate)
        curr_rms, _ = self.held_out_errors(self.current)
        current_compliance = stretch_compliance(self.current)
        accept = (counts >= self.min_held_out) & np.isfinite(cand_rms) & (cand_rms <= curr_rms) \
            & np.array([c is not None for c in corrections])
        # A muscle whose candidate leaves the range somewhere (a cubic extrapolated to a corner of the joint
        # ranges the robot never visited) keeps the coefficients in force; the others may still improve.
        near = self.near_bases()
        out_of_range = {}
        for i in np.nonzero(accept)[0]:
            c = candidate._muscles[i].coefficients
            lengths = self.check_bases.matrices[i] @ c
            deviation = np.abs(near.matrices[i] @ (c - self.start._muscles[i].coefficients))
            if not (np.all(np.isfinite(lengths)) and lengths.min() > 0.0 and lengths.max() <= self.max_length
                    and deviation.max() <= self.max_correction):
                accept[i] = False
                out_of_range[self.start.muscle_names[i]] = (float(np.min(lengths)), float(np.max(lengths)),
                                                            float(deviation.max()))
        report = {'frames': self.frames, 'out_of_range': out_of_range, 'held_out_rms_current': curr_rms.tolist(),
                  'held_out_rms_candidate': cand_rms.tolist(), 'accepted_muscles': int(accept.sum()),
                  'refused_muscles': [name for name, a, c in zip(self.start.muscle_names, accept, counts)
                                      if not a and c >= self.min_held_out]}
        self.last_report = report
        if not accept.any():
            report['decision'] = 'kept: no muscle improved on the held-out frames' + (
                f' within the range checks ({len(out_of_range)} muscles out of range)' if out_of_range else '')
            return None
        # Muscles not accepted keep the coefficients and compliance in force.
        merged, merged_compliance = [], current_compliance.copy()
        for i, muscle in enumerate(self.current._muscles):
            if accept[i]:
                merged.append(candidate._muscles[i].coefficients - self.start._muscles[i].coefficients)
                merged_compliance[i] = compliance[i]
            else:
                merged.append(muscle.coefficients - self.start._muscles[i].coefficients)
        model = with_correction(self.start, merged, merged_compliance, {
            'version': self.version + 1, 'frames': self.frames, 'bias_tension': self.bias_tension,
            'samples_fitted': self.samples_fitted.tolist()})
        try:
            check_model(model, self.start, self.check_bases, self.max_length, self.max_correction,
                        near)
        except ModelRefused as refusal:
            report['decision'] = f'refused: {refusal}'
            return None
        self.version += 1
        self.current = model
        report['decision'] = f'accepted as version {self.version}'
        return model
