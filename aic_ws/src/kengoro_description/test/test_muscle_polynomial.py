"""MusclePolynomialModel: fit accuracy on the elbow, analytic derivatives, YAML round trip."""

import dataclasses

import numpy as np
import pytest

from kengoro_description import GeometricModel, MusclePolynomialModel, load_description
from kengoro_description.description import parse_description
from kengoro_description.muscle_polynomial import monomial_exponents


@pytest.fixture(scope='module')
def elbow():
    description = load_description('elbow')
    return description, GeometricModel(description), MusclePolynomialModel.fit(description, 4, 2000, 0)


def test_exponents_count_total_degree():
    assert len(monomial_exponents(1, 4)) == 5
    assert len(monomial_exponents(2, 4)) == 15  # C(4 + 2, 2)
    assert monomial_exponents(2, 4).sum(axis=1).max() == 4


def test_fit_error_elbow_below_0_1_mm(elbow):
    description, _, model = elbow
    for name in description.muscle_names:
        assert model.fit_report[name]['rms'] < 1e-4
        assert model.fit_report[name]['max'] < 3e-4
    # a higher degree brings even the worst held-out sample under 0.1 mm
    fine = MusclePolynomialModel.fit(description, 6, 2000, 0)
    assert max(fine.fit_report[n]['max'] for n in description.muscle_names) < 1e-4


def test_lengths_match_geometric_model(elbow):
    description, geometric, model = elbow
    for q in np.linspace(description.joint_lower, description.joint_upper, 17):
        np.testing.assert_allclose(model.lengths(q), geometric.muscle_lengths(q), atol=3e-4)


def test_jacobian_is_derivative_of_lengths(elbow):
    description, geometric, model = elbow
    h = 1e-6
    for q in np.linspace(description.joint_lower + 0.01, description.joint_upper - 0.01, 9):
        fd = np.column_stack([(model.lengths(q + h * e) - model.lengths(q - h * e)) / (2 * h)
                              for e in np.eye(len(q))])
        np.testing.assert_allclose(model.jacobian(q), fd, atol=1e-8)
        # the polynomial's slope is worst at the range ends: within 2.5 mm/rad (~5 % of the largest arm)
        np.testing.assert_allclose(model.jacobian(q), geometric.muscle_jacobian(q), atol=2.5e-3)
        fd2 = (model.jacobian(q + h) - model.jacobian(q - h)) / (2 * h)
        np.testing.assert_allclose(model.hessians(q)[:, :, 0], fd2, atol=1e-6)


def test_flexion_signs(elbow):
    # flexion (negative angle) shortens the flexors and lengthens the triceps at mid range
    _, _, model = elbow
    jac = model.jacobian(np.array([-1.0]))[:, 0]
    assert jac[0] < -0.02 and jac[1] > 0.02 and jac[2] > 0.02


def test_save_load_round_trip(elbow, tmp_path):
    description, _, model = elbow
    path = tmp_path / 'sub' / 'elbow.yaml'
    model.save(path)
    loaded = MusclePolynomialModel.load(path)
    q = np.array([-0.7])
    np.testing.assert_array_equal(loaded.lengths(q), model.lengths(q))
    np.testing.assert_array_equal(loaded.jacobian(q), model.jacobian(q))
    assert loaded.model_name == 'elbow' and loaded.degree == 4
    assert loaded.fit_report['biceps_brachii'] == model.fit_report['biceps_brachii']
    loaded.check_matches(description)


def test_seeded_fit_is_reproducible(elbow):
    description, _, model = elbow
    again = MusclePolynomialModel.fit(description, 4, 2000, 0)
    np.testing.assert_array_equal(again.lengths(np.array([-1.3])), model.lengths(np.array([-1.3])))


TWO_JOINT = {
    'name': 'two_joint',
    'bodies': [
        {'name': 'upper', 'parent': 'world', 'pos': [0, 0, 0], 'mass': 1.0, 'com': [0, 0, -0.1],
         'inertia': [0.01, 0.01, 0.001], 'joints': [{'name': 'a', 'axis': [0, 1, 0], 'range': [-1.0, 1.0]}]},
        {'name': 'lower', 'parent': 'upper', 'pos': [0, 0, -0.3], 'mass': 1.0, 'com': [0, 0, -0.1],
         'inertia': [0.01, 0.01, 0.001], 'joints': [{'name': 'b', 'axis': [1, 0, 0], 'range': [-0.5, 1.5]}]},
    ],
    'muscles': [
        {'name': 'mono', 'joints': ['a'], 'route': [{'body': 'world', 'pos': [0.03, 0, 0.1]},
                                                    {'body': 'upper', 'pos': [0.02, 0, -0.1]}]},
        {'name': 'bi', 'joints': ['a', 'b'], 'route': [{'body': 'world', 'pos': [0.03, 0.02, 0.1]},
                                                       {'body': 'lower', 'pos': [0.0, 0.03, -0.05]}]},
    ],
    'module': dataclasses.asdict(load_description('elbow').module),
}


def test_two_joints_only_crossed_joints():
    description = parse_description(TWO_JOINT)
    model = MusclePolynomialModel.fit(description, 4, 1000, 1)
    geometric = GeometricModel(description)
    q = np.array([0.3, 0.6])
    jac = model.jacobian(q)
    assert jac[0, 1] == 0.0  # 'mono' does not cross joint b
    np.testing.assert_allclose(jac, geometric.muscle_jacobian(q), atol=2e-3)
    np.testing.assert_allclose(model.lengths(q), geometric.muscle_lengths(q), atol=3e-4)
    h = 1e-6
    fd = np.column_stack([(model.jacobian(q + h * e) - model.jacobian(q - h * e))[1] / (2 * h)
                          for e in np.eye(2)])
    np.testing.assert_allclose(model.hessians(q)[1], fd, atol=1e-6)
    # The EKF's one-pass evaluation gives the same three quantities.
    lengths, jacobian, hessians = model.evaluate(q)
    np.testing.assert_allclose(lengths, model.lengths(q), rtol=0, atol=1e-15)
    np.testing.assert_allclose(jacobian, jac, rtol=0, atol=1e-15)
    np.testing.assert_allclose(hessians, model.hessians(q), rtol=0, atol=1e-15)


def test_load_or_fit_checks_the_file_against_the_description(elbow, tmp_path):
    from kengoro_description.muscle_polynomial import load_or_fit
    description, _, model = elbow
    path = tmp_path / 'elbow.yaml'
    model.save(path)
    assert load_or_fit(description, str(path)).lengths(np.array([-1.0]))[0] == model.lengths(np.array([-1.0]))[0]
    other = parse_description(TWO_JOINT)
    with pytest.raises(ValueError):
        load_or_fit(other, str(path))
    assert load_or_fit(other, '').muscle_names == ['mono', 'bi']


def test_a_file_older_than_the_routes_is_refused(elbow, tmp_path):
    """Same names and joints, but one insertion moved 1 cm since the fit (a route edited without
    refitting): loading the file fails and says to refit; the file still loads for the unchanged model."""
    import copy

    from kengoro_description.description import load_raw
    from kengoro_description.muscle_polynomial import load_or_fit
    description, _, model = elbow
    path = tmp_path / 'elbow.yaml'
    model.save(path)
    raw = copy.deepcopy(load_raw('elbow'))
    moved = raw['muscles'][0]['route'][-1]
    moved['pos'] = [moved['pos'][0] + 0.01] + list(moved['pos'][1:])
    edited = parse_description(raw)
    lengths = [GeometricModel(d).muscle_lengths(np.array([-1.0]))[0] for d in (description, edited)]
    assert abs(lengths[1] - lengths[0]) > 2e-3
    with pytest.raises(ValueError, match='refit'):
        load_or_fit(edited, str(path))
    load_or_fit(description, str(path))


def test_muscles_over_the_same_joints_are_evaluated_together_with_the_same_result():
    """The arm's 18 polynomials fall into 5 groups by crossed joints (girdle 5, pectoralis major and
    latissimus dorsi 2, shoulder 8, biceps 1, elbow 2): one basis per group per tick. Lengths, Jacobian
    and Hessians equal each muscle's own polynomial at 200 random postures (to rounding, 1e-15 m)."""
    arm = load_description('arm')
    model = MusclePolynomialModel.fit(arm, degree=3, samples=400)
    assert sorted(len(g.rows) for g in model._groups) == [1, 2, 2, 5, 8]
    rng = np.random.default_rng(1)
    for q in rng.uniform(arm.joint_lower, arm.joint_upper, size=(200, len(arm.joints))):
        lengths, jacobian, hessians = model.evaluate(q)
        x = model._scaled(q)
        for i, muscle in enumerate(model._muscles):
            value, gradient, hessian = muscle.all_derivatives(x[muscle.joint_indices])
            assert lengths[i] == pytest.approx(value, abs=1e-13)
            np.testing.assert_allclose(jacobian[i, muscle.joint_indices], gradient, atol=1e-13)
            np.testing.assert_allclose(hessians[i][muscle.hessian_index], hessian, atol=1e-13)
        np.testing.assert_allclose(model.lengths(q), lengths, atol=1e-13)
        np.testing.assert_allclose(model.jacobian(q), jacobian, atol=1e-13)
