"""Online learning of the actual robot's muscle-length map (issue 17; Kawaharazuka et al., RA-L 2018, did it with
a network on Kengoro). No rclpy.

What is learned. The encoder of a muscle module reads the wire paid out by its pulley, calibrated to the
geometric model's length at the calibration posture (kengoro_sim.muscle_module). With the actual route's
length f(theta) and a wire of stiffness k, in the quasi-static limit

    l_encoder = f(theta) - (T - T_bias) / k

(the wire stretches by T / k, and calibration took place at T_bias). The model here keeps the polynomials'
form and learns, per muscle i,

    f_i(theta) = p_i(theta) + d_i(theta),     d_i = sum_t a_it b_t(x),  degree <= ``correction_degree``
    l_encoder_i = f_i(theta) - kappa_i (T_i - T_bias)

with p_i the start polynomial (fitted to the geometric model, or a learned file), b_t the monomials of the
scaled angles x of the joints the muscle crosses (as the polynomial's own, kengoro_description
muscle_polynomial), and kappa_i (m/N) the wire's compliance as the encoder sees it. The learned model is
again a MusclePolynomialModel (the correction is added to the polynomial's lowest monomials, which come
first in its basis) plus ``learned['stretch_compliance']``: every consumer evaluates it with the code it
already has, the numba kernel included, and a file of it starts any node through ``polynomial_file``.

Why this model and not a network: the error of the actual robot is smooth in the angles (wraps, guides, a
shifted centre of rotation, offsets of the attachments: docs/arm_model.md), and a cubic correction over a
muscle's own joints fits the arm's whole workspace to 5 % of its RMS error (measured: docs/learning.md) with
at most 84 coefficients per muscle; the problem is then linear in its unknowns, so the fit is one
regularised least-squares solve of the accumulated normal equations (the batch form of recursive least
squares: the same answer, exact, whatever the order of the samples), with no learning rate, no local
minima and a cost that does not grow with the data. The prior (ridge) pulls unobserved directions to the
geometric model, so postures the robot did not visit keep the geometric model's answer instead of a
network's arbitrary extrapolation; the muscle Jacobian stays the analytic derivative.

Samples: a vision frame (joint angles of the observed joints) paired with the muscle states of the same
tick. A muscle learns only from frames that observed every joint it crosses. The newest
``held_out_samples`` frames are kept out of the fit: a candidate muscle is accepted only if its RMS error on
them is not above the model in force (``propose``), and only if the whole candidate gives finite lengths in
(0, ``max_length``] and within ``max_correction`` of the start model at every check posture. Frames leave
the held-out window into the normal equations, oldest first.
"""

from collections import deque

import numpy as np

from kengoro_description.muscle_polynomial import MusclePolynomialModel, monomial_exponents, monomials

CORRECTION_DEGREE = 3
"""Total degree of the learned correction: 5 % of the arm's RMS model error left over its whole workspace
(degree 2: 11 %, 4: 3 % with 210 coefficients for the 6-joint muscles; docs/learning.md)."""
CORRECTION_PRIOR = 0.02
"""m: prior standard deviation of a correction coefficient (the arm's errors reach 53 mm, its RMS 1-25 mm)."""
COMPLIANCE_PRIOR = 5e-5
"""m/N: prior standard deviation of the compliance (the arm's wires: rest length / (E A) = 0.5-2.7e-5 m/N)."""
SAMPLE_NOISE = 1e-3
"""m: the residual a sample has (vision's angle noise through the moment arms, encoder, friction)."""
HELD_OUT_SAMPLES = 150
"""Newest frames kept out of the fit to judge a candidate: 5 s of a 30 Hz camera."""
MIN_HELD_OUT = 30
"""A muscle with fewer held-out frames that observed it is not updated (its candidate cannot be judged)."""


class ModelRefused(ValueError):
    """A model that must not reach the controllers (non-finite, out of range)."""


def check_model(model: MusclePolynomialModel, reference: MusclePolynomialModel, postures: np.ndarray,
                max_length: float, max_correction: float, near_postures: np.ndarray = None) -> None:
    """Raise ModelRefused unless ``model`` has finite coefficients and compliances, finite lengths in
    (0, ``max_length``] m at every posture of ``postures`` and within ``max_correction`` m of ``reference``
    at every posture of ``near_postures`` (default ``postures``): where the data were, a larger correction
    than the robot's designed error is a fault, not a finding; far from them a polynomial's extrapolation
    may be large, and only the range check applies."""
    for coefficients in (m.coefficients for m in model._muscles):
        if not np.all(np.isfinite(coefficients)):
            raise ModelRefused('non-finite polynomial coefficients')
    compliance = stretch_compliance(model)
    if not np.all(np.isfinite(compliance)) or np.any(compliance < 0.0):
        raise ModelRefused('non-finite or negative stretch compliance')
    lengths = model.lengths_batch(postures)
    if not np.all(np.isfinite(lengths)):
        raise ModelRefused('non-finite lengths')
    low, high = lengths.min(axis=0), lengths.max(axis=0)
    worst = int(np.argmin(low)) if low.min() <= 0.0 else int(np.argmax(high))
    if low.min() <= 0.0 or high.max() > max_length:
        raise ModelRefused(f'{model.muscle_names[worst]}: lengths {low[worst]:.4f}..{high[worst]:.4f} m outside '
                           f'(0, {max_length}]')
    near = postures if near_postures is None else near_postures
    deviation = np.abs(model.lengths_batch(near) - reference.lengths_batch(near)).max(axis=0)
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
    where a candidate's lengths must lie in (0, ``max_length``] (``check_model``, best the whole joint range);
    the same postures pulled into the box of the angles observed so far are where it must stay within
    ``max_correction`` of the start model.
    """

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
        self.check_postures = np.atleast_2d(np.asarray(check_postures, dtype=float))
        self.max_length, self.max_correction = float(max_length), float(max_correction)
        self.held_out_samples, self.min_held_out = int(held_out_samples), int(min_held_out)
        self.start_compliance = stretch_compliance(start)
        joint_index = {name: j for j, name in enumerate(start.joint_names)}
        self._joints, self._exponents, self._normal, self._rhs, self._prior = [], [], [], [], []
        for muscle, joints in zip(start._muscles, start.muscle_joints):
            e = monomial_exponents(len(joints), correction_degree)
            if not np.array_equal(muscle.exponents[:len(e)], e):
                raise ValueError(f'{muscle.name}: the polynomial\'s basis does not start with the monomials of '
                                 f'degree <= {correction_degree}')
            self._joints.append(np.array([joint_index[j] for j in joints], dtype=int))
            self._exponents.append(e)
            p = len(e) + 1                                            # correction terms, then kappa
            self._normal.append(np.zeros((p, p)))
            self._rhs.append(np.zeros(p))
            # Ridge = Gaussian prior: (noise / prior std)^2 on the diagonal of the normal equations.
            self._prior.append(np.diag([(sample_noise / correction_prior) ** 2] * len(e)
                                       + [(sample_noise / compliance_prior) ** 2]))
        self._held_out = deque()
        self._seen_low = np.full(len(start.joint_names), np.inf)
        self._seen_high = np.full(len(start.joint_names), -np.inf)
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
        usable = np.array([observed[j].all() for j in self._joints])
        self._seen_low[observed] = np.minimum(self._seen_low[observed], angles[observed])
        self._seen_high[observed] = np.maximum(self._seen_high[observed], angles[observed])
        self._held_out.append((angles.copy(), usable, lengths.copy(), tensions.copy()))
        self.frames += 1
        while len(self._held_out) > self.held_out_samples:
            self._fit_in(*self._held_out.popleft())

    def _features(self, i: int, angles: np.ndarray, tension: float) -> np.ndarray:
        j = self._joints[i]
        x = (angles[j] - self.start.centre[j]) / self.start.half_range[j]
        return np.append(monomials(x[None, :], self._exponents[i])[0], -(tension - self.bias_tension))

    def _residual_target(self, i: int, angles, length, tension) -> float:
        """What the correction and the compliance explain: the encoder length minus the start model's."""
        start_length = self.start._muscles[i].value(
            (angles[self._joints[i]] - self.start.centre[self._joints[i]]) / self.start.half_range[self._joints[i]])
        return length - start_length + self.start_compliance[i] * (tension - self.bias_tension)

    def _fit_in(self, angles, usable, lengths, tensions) -> None:
        for i in np.nonzero(usable)[0]:
            phi = self._features(i, angles, tensions[i])
            self._normal[i] += np.outer(phi, phi)
            self._rhs[i] += phi * self._residual_target(i, angles, lengths[i], tensions[i])
            self.samples_fitted[i] += 1

    # --- candidates -------------------------------------------------------------------------------
    def solve(self):
        """(corrections per muscle, compliance per muscle m/N) of the normal equations so far; a muscle without
        samples gets None and its start compliance."""
        corrections, compliance = [], self.start_compliance.copy()
        for i in range(len(self._normal)):
            if self.samples_fitted[i] == 0:
                corrections.append(None)
                continue
            beta = np.linalg.solve(self._normal[i] + self._prior[i], self._rhs[i])
            corrections.append(beta[:-1])
            compliance[i] = self.start_compliance[i] + beta[-1]
        return corrections, compliance

    def near_postures(self) -> np.ndarray:
        """``check_postures`` pulled into the box of the observed angles (a joint never observed: unchanged)."""
        seen = self._seen_low <= self._seen_high
        return np.where(seen, np.clip(self.check_postures, self._seen_low, self._seen_high), self.check_postures)

    def held_out_errors(self, model: MusclePolynomialModel) -> tuple:
        """(RMS error (m) per muscle of ``model`` on the held-out frames that observed it, frame count per
        muscle): encoder length against the model's length with the stretch of the frame's tension."""
        m = len(model.muscle_names)
        if not self._held_out:
            return np.full(m, np.nan), np.zeros(m, dtype=int)
        angles = np.stack([f[0] for f in self._held_out])
        usable = np.stack([f[1] for f in self._held_out])
        lengths = np.stack([f[2] for f in self._held_out])
        tensions = np.stack([f[3] for f in self._held_out])
        predicted = model.lengths_batch(np.where(np.isfinite(angles), angles, model.centre)) \
            - stretch_compliance(model) * (tensions - self.bias_tension)
        squared = np.where(usable, (predicted - lengths) ** 2, 0.0)
        counts = usable.sum(axis=0)
        with np.errstate(invalid='ignore', divide='ignore'):
            rms = np.sqrt(squared.sum(axis=0) / counts)
        return rms, counts

    def propose(self):
        """Fit, judge and return the model to put in force, or None to keep the current one. A muscle's
        candidate replaces its current polynomial only if it is not worse on the held-out frames (and at least
        ``min_held_out`` of them observed it); the whole result must pass ``check_model``. ``last_report``
        says what was decided and why."""
        corrections, compliance = self.solve()
        candidate = with_correction(self.start, corrections, compliance, {})
        cand_rms, counts = self.held_out_errors(candidate)
        curr_rms, _ = self.held_out_errors(self.current)
        current_compliance = stretch_compliance(self.current)
        accept = (counts >= self.min_held_out) & np.isfinite(cand_rms) & (cand_rms <= curr_rms) \
            & np.array([c is not None for c in corrections])
        report = {'frames': self.frames, 'held_out_rms_current': curr_rms.tolist(),
                  'held_out_rms_candidate': cand_rms.tolist(), 'accepted_muscles': int(accept.sum()),
                  'refused_muscles': [name for name, a, c in zip(self.start.muscle_names, accept, counts)
                                      if not a and c >= self.min_held_out]}
        self.last_report = report
        if not accept.any():
            report['decision'] = 'kept: no muscle improved on the held-out frames'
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
            check_model(model, self.start, self.check_postures, self.max_length, self.max_correction,
                        self.near_postures())
        except ModelRefused as refusal:
            report['decision'] = f'refused: {refusal}'
            return None
        self.version += 1
        self.current = model
        report['decision'] = f'accepted as version {self.version}'
        return model
