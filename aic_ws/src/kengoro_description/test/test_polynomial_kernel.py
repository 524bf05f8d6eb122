"""The compiled polynomial evaluation (polynomial_kernel) against the numpy reference
(MusclePolynomialModel.evaluate_reference / jacobian_reference) on random models with the elbow's, the arm's
and the body's muscle structure and on random postures."""

import numpy as np
import pytest

from kengoro_description import MusclePolynomialModel, load_description, polynomial_kernel
from kengoro_description.muscle_polynomial import monomial_exponents

RELATIVE = 1e-12
"""Of the largest reference entry: the kernel sums in another order than BLAS, and OpenBLAS picks its own
summation by CPU (on an AVX-512 AMD EPYC even the lengths of the same BLAS call differed from the reference
in the last bit, 2.8e-17 m; bit for bit on the AVX2 machines before). A few roundings of 1e-16 each over at
most a few hundred terms."""


def random_model(model: str, degree: int, seed: int = 0) -> MusclePolynomialModel:
    """A polynomial model of ``model``'s joints and muscles with random coefficients (lengths of ~0.3 m
    varying by a few cm over the range)."""
    d = load_description(model)
    rng = np.random.default_rng(seed)
    exponents = [monomial_exponents(len(m.joints), degree) for m in d.muscles]
    coefficients = [np.concatenate([[0.3], 0.02 * rng.standard_normal(len(e) - 1)]) for e in exponents]
    centre, half = (d.joint_upper + d.joint_lower) / 2, (d.joint_upper - d.joint_lower) / 2
    return MusclePolynomialModel(model, d.joint_names, d.muscle_names, [list(m.joints) for m in d.muscles],
                                 exponents, coefficients, centre, half, degree), d


@pytest.mark.parametrize('model,degree', [('elbow', 4), ('elbow', 6), ('arm', 4), ('body', 3), ('body', 5)])
def test_kernel_matches_the_numpy_reference(model, degree):
    polynomial, d = random_model(model, degree)
    rng = np.random.default_rng(1)
    for _ in range(40):
        q = rng.uniform(d.joint_lower, d.joint_upper)
        fast, reference = polynomial.evaluate(q), polynomial.evaluate_reference(q)
        for got, want in ((fast[0], reference[0]), (fast[1], reference[1]), (fast[2], reference[2]),
                          (polynomial.jacobian(q), polynomial.jacobian_reference(q))):
            np.testing.assert_allclose(got, want, rtol=0, atol=RELATIVE * np.max(np.abs(want)))
        np.testing.assert_array_equal(fast[1], polynomial.jacobian(q))   # one kernel: the same numbers


def test_kernel_on_a_subset_and_repeatable():
    polynomial, d = random_model('body', 4, seed=2)
    joints, muscles = d.muscle_groups()[2]
    subset = polynomial.subset(joints, muscles)
    q = np.random.default_rng(3).uniform(d.joint_lower, d.joint_upper)
    first = subset.evaluate(q[joints])
    for _ in range(3):
        for a, b in zip(first, subset.evaluate(q[joints])):
            np.testing.assert_array_equal(a, b)   # deterministic, bit for bit
    np.testing.assert_array_equal(first[0], polynomial.evaluate(q)[0][muscles])
    np.testing.assert_array_equal(first[1], polynomial.evaluate(q)[1][np.ix_(muscles, joints)])


def test_kernel_checks_the_posture():
    polynomial, _ = random_model('arm', 2)
    with pytest.raises(ValueError):
        polynomial.evaluate(np.zeros(3))
    with pytest.raises(ValueError):
        polynomial.jacobian(np.zeros(8))


def test_read_only_angles_run_the_kernel_the_set_up_compiled():
    """The AIC's angles are a read-only view into a received message: the same Jacobian and lengths, from the
    kernel compiled for writable arrays, with no second compilation."""
    from kengoro_description import polynomial_kernel
    polynomial, d = random_model('arm', 3, seed=6)
    q = d.calibration_vector().astype(float)
    expected = polynomial.jacobian(q), polynomial.evaluate(q)
    count = len(polynomial_kernel.evaluate.signatures)
    q.setflags(write=False)
    np.testing.assert_array_equal(polynomial.jacobian(q), expected[0])
    for got, want in zip(polynomial.evaluate(q), expected[1]):
        np.testing.assert_array_equal(got, want)
    assert len(polynomial_kernel.evaluate.signatures) == count


def fresh_model(like: MusclePolynomialModel, coefficients) -> MusclePolynomialModel:
    """``like``'s muscles, joints and monomials with ``coefficients``, built from scratch (no shared tables)."""
    return MusclePolynomialModel(like.model_name, like.joint_names, like.muscle_names, like.muscle_joints,
                                 [m.exponents for m in like._muscles], coefficients, like.centre,
                                 like.half_range, like.degree)


@pytest.mark.parametrize('model,degree', [('elbow', 4), ('arm', 5), ('body', 3)])
def test_a_model_with_new_coefficients_packs_as_one_built_from_scratch(model, degree):
    # A learned model takes its start model's layout (PackLayout) instead of rebuilding the derivative tables;
    # the kernel's arrays must be those a model built from nothing has, bit for bit, for the whole model and
    # for the EKF's subsets taken from it. Coefficients exactly 0 in the top monomials included: the layout
    # is the basis's, not the values'.
    start, d = random_model(model, degree)
    start.packed()
    rng = np.random.default_rng(5)
    for trial in range(3):
        coefficients = [m.coefficients * (1.0 + 0.1 * rng.standard_normal(m.coefficients.shape))
                        for m in start._muscles]
        if trial == 2:
            for c in coefficients:
                c[len(c) // 2:] = 0.0
        learned = start.with_coefficients(coefficients, {'stretch_compliance': [1e-5] * len(coefficients)})
        scratch = fresh_model(start, coefficients)
        for got, want in zip(learned.packed(), polynomial_kernel.pack(scratch)):
            np.testing.assert_array_equal(got, want)
        q = rng.uniform(d.joint_lower, d.joint_upper)
        for got, want in zip(learned.evaluate(q), scratch.evaluate_reference(q)):
            np.testing.assert_allclose(got, want, rtol=0, atol=RELATIVE * np.max(np.abs(want)))
        for joints, muscles in d.muscle_groups():
            start.subset(joints, muscles).packed()       # the template, as the EKF builds it at start-up
            got_subset = learned.subset(joints, muscles)
            want_subset = scratch.subset(joints, muscles)
            assert got_subset.muscle_names == want_subset.muscle_names
            assert got_subset.stretch_compliance().tolist() == [1e-5] * len(muscles)
            for got, want in zip(got_subset.packed(), polynomial_kernel.pack(want_subset)):
                np.testing.assert_array_equal(got, want)
