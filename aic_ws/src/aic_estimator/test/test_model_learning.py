"""MuscleMapLearner on synthetic data with a known map: the arm's polynomials plus a known cubic correction and a
known wire compliance stand for the actual robot; frames are its lengths at random postures, seen through a
noisy camera. The expected values are the known map itself (it made the data), never the learner's output."""

from pathlib import Path

import numpy as np
import pytest

from aic_estimator.model_learning import (
    ModelRefused,
    MuscleMapLearner,
    check_model,
    correction_prior_precision,
    stretch_compliance,
    unstretched_lengths,
    with_correction,
)
from kengoro_description import MusclePolynomialModel, load_description
from kengoro_description.muscle_polynomial import monomial_exponents

BIAS = 19.6133          # N, T_bias
ANGLE_NOISE = np.radians(0.5)
ENCODER_NOISE = 1e-4    # m


@pytest.fixture(scope='module')
def arm():
    description = load_description('arm')
    return description, MusclePolynomialModel.fit(description, degree=4, samples=600, held_out=50)


def known_map(start, seed=5):
    """The 'actual robot': a quadratic correction (the learner's degree) of up to a few cm per muscle and a
    compliance of 0.5-3e-5 m/N. A muscle's correction is scaled down where it would take the muscle below half
    its shortest start length somewhere in the joint ranges (a wire has a length)."""
    rng = np.random.default_rng(seed)
    corrections = [rng.normal(0.0, 0.015, len(monomial_exponents(len(j), 2))) for j in start.muscle_joints]
    for c in corrections:
        c[0] = 0.0
    compliance = rng.uniform(0.5e-5, 3e-5, len(start.muscle_names))
    box = start.centre + start.half_range * rng.uniform(-1.0, 1.0, size=(2000, len(start.centre)))
    start_lengths = start.lengths_batch(box)
    shortest = start_lengths.min(axis=0)
    change = with_correction(start, corrections, compliance, {}).lengths_batch(box) - start_lengths
    scale = np.minimum(1.0, 0.5 * shortest / np.abs(change).max(axis=0))
    return with_correction(start, [c * f for c, f in zip(corrections, scale)], compliance, {})


def frames(description, truth, count, seed=7, offset=0.0):
    """(observed angles, true angles, encoder lengths, tensions) of ``count`` postures of the inner 60 % of
    every joint range."""
    rng = np.random.default_rng(seed)
    centre = (description.joint_lower + description.joint_upper) / 2
    half = (description.joint_upper - description.joint_lower) / 2 * 0.6
    q = rng.uniform(centre - half, centre + half, size=(count, len(centre)))
    tensions = rng.uniform(BIAS, 400.0, size=(count, len(truth.muscle_names)))
    lengths = truth.lengths_batch(q) - stretch_compliance(truth) * (tensions - BIAS) + offset \
        + rng.normal(0.0, ENCODER_NOISE, tensions.shape)
    return q + rng.normal(0.0, ANGLE_NOISE, q.shape), q, lengths, tensions


def check_postures(description, count=200, seed=3):
    return np.random.default_rng(seed).uniform(description.joint_lower, description.joint_upper,
                                               size=(count, len(description.joint_names)))


def feed(learner, data, observed=None):
    seen, _, lengths, tensions = data
    observed = np.ones(seen.shape[1], dtype=bool) if observed is None else observed
    for row in range(len(seen)):
        learner.add_frame(seen[row], observed, lengths[row], tensions[row])


def test_the_learner_recovers_a_known_map_and_compliance(arm):
    description, start = arm
    truth = known_map(start)
    learner = MuscleMapLearner(start, BIAS, check_postures(description))
    feed(learner, frames(description, truth, 3000))
    model = learner.propose()
    assert model is not None and learner.version == 1
    # Held out: postures the frames did not contain, inside the region they covered.
    _, q, _, _ = frames(description, truth, 500, seed=99)
    before = np.sqrt(np.mean((start.lengths_batch(q) - truth.lengths_batch(q)) ** 2))
    after = np.sqrt(np.mean((model.lengths_batch(q) - truth.lengths_batch(q)) ** 2))
    assert before > 0.006                     # the known map is millimetres to centimetres off the start
    assert after < 0.05 * before, (before, after)
    assert after < 1e-3
    np.testing.assert_allclose(stretch_compliance(model), stretch_compliance(truth), rtol=0.15)
    # The encoder length with the stretch taken out is what the polynomial predicts.
    seen, q, lengths, tensions = frames(description, truth, 5, seed=4)
    np.testing.assert_allclose(unstretched_lengths(model, lengths, tensions, BIAS),
                               truth.lengths_batch(q), atol=3e-3)


def test_a_one_joint_muscle_learns_a_correction_beyond_the_quadratic(arm):
    """The triceps crosses the elbow alone: a cubic-plus-quartic error in the elbow angle (1 cm at the range's
    ends) is learned to under 5 % of its RMS, which a quadratic correction cannot do (its best fit leaves
    40 %, by least squares on the same postures, computed here; the learner leaves 3.3 %)."""
    description, start = arm
    triceps = start.muscle_names.index('triceps_brachii')
    exponents = start._muscles[triceps].exponents[:, 0]
    correction = np.zeros(4 + 1)
    correction[[3, 4]] = [0.008, 0.002]            # x^3 and x^4 of the scaled elbow angle (m)
    assert list(exponents[:5]) == [0, 1, 2, 3, 4]
    corrections = [None] * len(start.muscle_names)
    corrections[triceps] = correction
    truth = with_correction(start, corrections, stretch_compliance(start), {})
    learner = MuscleMapLearner(start, BIAS, check_postures(description))
    feed(learner, frames(description, truth, 2000))
    model = learner.propose()
    assert model is not None
    _, q, _, _ = frames(description, truth, 500, seed=99)
    error_before = start.lengths_batch(q)[:, triceps] - truth.lengths_batch(q)[:, triceps]
    error_after = model.lengths_batch(q)[:, triceps] - truth.lengths_batch(q)[:, triceps]
    def rms(e):
        return np.sqrt(np.mean(e ** 2))
    elbow = description.joint_names.index('elbow_pitch')
    x = (q[:, elbow] - start.centre[elbow]) / start.half_range[elbow]
    quadratic = np.vander(x, 3)
    residual = error_before - quadratic @ np.linalg.lstsq(quadratic, error_before, rcond=None)[0]
    assert rms(residual) > 0.3 * rms(error_before)        # a quadratic could not follow it
    assert rms(error_after) < 0.05 * rms(error_before), (rms(error_before), rms(error_after))


def test_a_muscle_learns_only_from_frames_that_saw_all_its_joints(arm):
    description, start = arm
    truth = known_map(start)
    observed = np.array([name.startswith('shoulder') or name == 'elbow_pitch' for name in description.joint_names])
    learner = MuscleMapLearner(start, BIAS, check_postures(description))
    feed(learner, frames(description, truth, 1500), observed)
    model = learner.propose()
    assert model is not None
    for i, joints in enumerate(start.muscle_joints):
        sees_all = all(observed[description.joint_names.index(j)] for j in joints)
        same = np.array_equal(model._muscles[i].coefficients, start._muscles[i].coefficients)
        assert same != sees_all, start.muscle_names[i]


def test_a_candidate_worse_on_the_held_out_frames_is_refused(arm):
    description, start = arm
    # The robot is the start model; a faulty batch (encoders 30 mm off) reaches the fit, then good frames fill
    # the held-out window: the candidate is worse there than the model in force.
    learner = MuscleMapLearner(start, BIAS, check_postures(description), held_out_samples=100)
    feed(learner, frames(description, start, 600, offset=0.03))
    feed(learner, frames(description, start, 100, seed=8))
    assert learner.propose() is None
    assert learner.current is start and learner.version == 0
    assert len(learner.last_report['refused_muscles']) == len(start.muscle_names)


def test_a_candidate_beyond_the_allowed_correction_never_reaches_the_controllers(arm):
    description, start = arm
    # Every frame says 0.3 m more than the model (a unit error upstream): better on the held-out frames, but
    # beyond max_correction.
    learner = MuscleMapLearner(start, BIAS, check_postures(description), max_correction=0.1)
    feed(learner, frames(description, start, 800, offset=0.3))
    assert learner.propose() is None and learner.current is start
    assert set(learner.last_report['out_of_range']) == set(start.muscle_names)


def test_check_model_refuses_non_finite_and_out_of_range_models(arm):
    description, start = arm
    postures = check_postures(description)
    n = len(start.muscle_names)
    nan = [np.full(3, np.nan) if i == 2 else None for i in range(n)]
    with pytest.raises(ModelRefused, match='non-finite'):
        check_model(with_correction(start, nan, np.zeros(n), {}), start, postures, 2.0, 0.1)
    long = [np.array([2.5]) if i == 0 else None for i in range(n)]
    with pytest.raises(ModelRefused, match='outside'):
        check_model(with_correction(start, long, np.zeros(n), {}), start, postures, 2.0, 10.0)
    with pytest.raises(ModelRefused, match='compliance'):
        check_model(with_correction(start, [None] * n, np.full(n, np.inf), {}), start, postures, 2.0, 0.1)
    check_model(with_correction(start, [None] * n, np.full(n, 1e-5), {}), start, postures, 2.0, 0.1)


def test_non_finite_frames_are_dropped(arm):
    description, start = arm
    learner = MuscleMapLearner(start, BIAS, check_postures(description))
    seen, _, lengths, tensions = frames(description, start, 3)
    lengths[1, 0] = np.nan
    for row in range(3):
        learner.add_frame(seen[row], np.ones(seen.shape[1], dtype=bool), lengths[row], tensions[row])
    assert learner.frames == 2


def test_a_learned_model_survives_its_file(arm, tmp_path):
    description, start = arm
    truth = known_map(start)
    path = tmp_path / 'learned.yaml'
    truth.learned['version'] = 3
    truth.save(path)
    loaded = MusclePolynomialModel.load(path)
    loaded.check_matches(description)       # a learned file is off the geometric model on purpose
    q = check_postures(description, 20)
    np.testing.assert_array_equal(loaded.lengths_batch(q), truth.lengths_batch(q))
    np.testing.assert_array_equal(stretch_compliance(loaded), stretch_compliance(truth))
    group_joints, group_muscles = description.muscle_groups()[0]
    np.testing.assert_array_equal(stretch_compliance(loaded.subset(group_joints, group_muscles)),
                                  stretch_compliance(truth)[group_muscles])


def test_a_muscle_out_of_range_keeps_its_model_and_the_others_learn(arm):
    description, start = arm
    truth = known_map(start)
    seen, q, lengths, tensions = frames(description, truth, 1500)
    lengths[:, 0] += 0.3                     # trapezius_upper's encoder 0.3 m off: beyond max_correction
    learner = MuscleMapLearner(start, BIAS, check_postures(description), max_correction=0.1)
    feed(learner, (seen, q, lengths, tensions))
    model = learner.propose()
    assert model is not None
    assert 'trapezius_upper' in learner.last_report['out_of_range']
    np.testing.assert_array_equal(model._muscles[0].coefficients, start._muscles[0].coefficients)
    _, q, _, _ = frames(description, truth, 300, seed=98)
    error = np.abs(model.lengths_batch(q) - truth.lengths_batch(q))[:, 1:]
    assert np.sqrt(np.mean(error ** 2)) < 2e-3


def test_the_correction_prior_is_the_monomials_mean_square_over_the_joint_ranges():
    # Independent of the closed form: Gauss-Legendre quadrature of b_s b_t over [-1, 1]^2, divided by the
    # box's area (x uniform), times the number of terms.
    exponents = monomial_exponents(2, 3)
    nodes, weights = np.polynomial.legendre.leggauss(8)
    x, y = np.meshgrid(nodes, nodes, indexing='ij')
    w = np.outer(weights, weights) / 4.0
    basis = np.stack([x ** a * y ** b for a, b in exponents])              # (terms, 8, 8)
    expected = len(exponents) * np.einsum('sij,tij,ij->st', basis, basis, w)
    np.testing.assert_allclose(correction_prior_precision(exponents), expected, rtol=1e-12, atol=1e-15)
    # Under this prior a correction's mean square over the box is the prior variance, in expectation:
    # E[a^T G a] = tr(G (t G)^-1) = 1.
    gram = expected / len(exponents)
    assert np.trace(gram @ np.linalg.inv(expected)) == pytest.approx(1.0, rel=1e-9)


def test_learned_on_part_of_the_ranges_the_model_is_better_over_all_of_them():
    """The actual arm (MuJoCo's wrapped routes, the designed model error), frames only in the inner 35 % of a
    box of arm postures: the learned model must also be better than the geometric one in the rest of the box,
    where no frame was. Measured here: 0.13 of the geometric model's RMS error with the quadratic correction
    (0.27 with the former cubic one, 0.38 with the cubic and the former ridge per coefficient, which this test
    then fails)."""
    from aic_analysis.learning import true_compliance, true_lengths
    from kengoro_description.muscle_polynomial import load_or_fit
    description = load_description('arm')
    start = load_or_fit(description, str(Path(__file__).resolve().parents[4] / 'config/muscle_polynomials/arm.yaml'))
    low = np.radians([0, -15, 0, 0, -30, -40, -100])          # the learning experiment's box, joint order
    high = np.radians([25, 15, 60, 120, 60, 40, 0])
    assert description.joint_names[0] == 'scapula_elevation' and description.joint_names[-1] == 'elbow_pitch'
    rng = np.random.default_rng(1)
    centre, half = (low + high) / 2, (high - low) / 2 * 0.35
    visited = rng.uniform(centre - half, centre + half, size=(3000, len(low)))
    tensions = rng.uniform(BIAS, 300.0, size=(len(visited), len(description.muscle_names)))
    lengths = true_lengths(description, visited) - true_compliance(description) * (tensions - BIAS) \
        + rng.normal(0.0, ENCODER_NOISE, tensions.shape)
    learner = MuscleMapLearner(start, BIAS, check_postures(description))
    feed(learner, (visited + rng.normal(0.0, ANGLE_NOISE, visited.shape), visited, lengths, tensions))
    model = learner.propose()
    assert model is not None
    box = np.random.default_rng(5).uniform(low, high, size=(400, len(low)))
    truth = true_lengths(description, box)
    before = np.sqrt(np.mean((start.lengths_batch(box) - truth) ** 2))
    after = np.sqrt(np.mean((model.lengths_batch(box) - truth) ** 2))
    assert before > 0.01                      # the arm's designed error: centimetres
    assert after < 0.35 * before, (before, after)
