"""JointAngleEKF on synthetic data: muscle lengths and velocities of the geometric model along a known
elbow trajectory, plus noise."""

import numpy as np
import pytest

from aic_estimator.ekf import JointAngleEKF
from kengoro_description import GeometricModel, MusclePolynomialModel, load_description

DT_NS = 10_000_000  # 100 Hz


@pytest.fixture(scope='module')
def elbow():
    description = load_description('elbow')
    return description, GeometricModel(description), MusclePolynomialModel.fit(description)


def trajectory(t):
    """Elbow angle (rad) and velocity (rad/s): a 0.5 Hz swing around -1.2 rad."""
    return -1.2 + 0.8 * np.sin(np.pi * t), 0.8 * np.pi * np.cos(np.pi * t)


def make_filter(description, polynomial, **kw):
    return JointAngleEKF(polynomial, description.joint_lower, description.joint_upper,
                         description.calibration_vector(), **kw)


def run(description, geometric, polynomial, steps, length_noise=5e-4, velocity_noise=5e-3, seed=3):
    rng = np.random.default_rng(seed)
    ekf = make_filter(description, polynomial, length_noise=length_noise, velocity_noise=velocity_noise,
                      acceleration_noise=50.0)
    errors = []
    for k in range(steps):
        theta, theta_dot = trajectory(k * DT_NS * 1e-9)
        q = np.array([theta])
        lengths = geometric.muscle_lengths(q) + rng.normal(0, length_noise, 3)
        velocities = geometric.muscle_jacobian(q) @ np.array([theta_dot]) + rng.normal(0, velocity_noise, 3)
        est, est_dot = ekf.step(k * DT_NS, lengths, velocities)
        errors.append((est[0] - theta, est_dot[0] - theta_dot))
    return ekf, np.array(errors)


def test_converges_from_wrong_initial_guess(elbow):
    description, geometric, polynomial = elbow
    # starts at the calibration posture 0 rad while the arm is at -1.2 rad
    _, errors = run(description, geometric, polynomial, 400)
    assert abs(errors[0, 0]) > 0.05 or abs(errors[0, 1]) > 0.5  # the first estimate is still wrong...
    assert np.max(np.abs(errors[50:, 0])) < 0.02            # ...but after 0.5 s within 0.02 rad
    assert np.sqrt(np.mean(errors[50:, 0] ** 2)) < 0.008
    assert np.sqrt(np.mean(errors[50:, 1] ** 2)) < 0.15     # rad/s


def test_noise_free_tracks_exactly(elbow):
    description, geometric, polynomial = elbow
    _, errors = run(description, geometric, polynomial, 300, length_noise=1e-5, velocity_noise=1e-4)
    assert np.max(np.abs(errors[100:, 0])) < 2e-3


def test_estimate_stays_inside_joint_range(elbow):
    description, geometric, polynomial = elbow
    ekf = make_filter(description, polynomial, length_noise=1e-4, velocity_noise=1e-3)
    lower, upper = description.joint_lower[0], description.joint_upper[0]
    # lengths of a posture beyond the upper limit (overextension by 0.1 rad), moving further out. Not much
    # further: the model's triceps runs over its relay above the olecranon, which the olecranon passes at
    # +14.3 deg (the angle between them at 0 deg, atan2 of the route points about the axis: 161.6 - 147.3
    # deg); beyond, the triceps shortens again and its lengths no longer say "further out".
    q = np.array([upper + 0.1])
    lengths = geometric.muscle_lengths(q)
    velocities = geometric.muscle_jacobian(q) @ np.array([1.0])
    for k in range(20):
        est, est_dot = ekf.step(k * DT_NS, lengths, velocities)
        assert lower <= est[0] <= upper
    assert est[0] == upper and est_dot[0] == 0.0


def test_measurement_jacobian_matches_finite_differences(elbow):
    description, _, polynomial = elbow
    ekf = make_filter(description, polynomial)
    x = np.array([-0.9, 1.3])
    h = 1e-6
    fd = np.column_stack([(ekf.measurement(x + h * e) - ekf.measurement(x - h * e)).ravel() / (2 * h)
                          for e in np.eye(2)])
    np.testing.assert_allclose(ekf.measurement_jacobian(x), fd, atol=1e-7)


def test_rejects_bad_time_and_input(elbow):
    description, geometric, polynomial = elbow
    ekf = make_filter(description, polynomial)
    lengths = geometric.muscle_lengths(np.zeros(1))
    ekf.step(DT_NS, lengths, np.zeros(3))
    with pytest.raises(ValueError):
        ekf.step(DT_NS, lengths, np.zeros(3))
    with pytest.raises(ValueError):
        ekf.step(2 * DT_NS, lengths * np.nan, np.zeros(3))
    with pytest.raises(ValueError):
        ekf.step(2 * DT_NS, lengths[:2], np.zeros(2))


def test_information_form_update_equals_the_kalman_gain_form(elbow):
    """The update in information form gives filterpy's gain-form posterior (state and covariance)."""
    from filterpy.kalman import ExtendedKalmanFilter

    description, geometric, polynomial = elbow
    ekf = make_filter(description, polynomial, length_noise=5e-4, velocity_noise=5e-3)
    reference = ExtendedKalmanFilter(dim_x=2, dim_z=6)
    reference.x, reference.P, reference.R = ekf._filter.x.copy(), ekf._filter.P.copy(), ekf._filter.R.copy()
    q, q_dot = np.array([-0.9]), np.array([0.4])
    lengths = geometric.muscle_lengths(q)
    velocities = geometric.muscle_jacobian(q) @ q_dot
    h, H = ekf.linearise(reference.x)
    reference.update(np.concatenate([lengths, velocities]).reshape(-1, 1), lambda _x: H, lambda _x: h)
    ekf.step(0, lengths, velocities)
    np.testing.assert_allclose(ekf._filter.x, reference.x, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(ekf._filter.P, reference.P, rtol=1e-7, atol=1e-14)


def test_grouped_filter_is_one_filter_per_independent_group():
    """On the body each group's filter sees only its own muscles: the estimate of a leg is the same whether
    or not an arm moves, and with one group the grouped filter is the plain one."""
    from aic_estimator.ekf import GroupedJointAngleEKF

    body = load_description('body')
    polynomial = MusclePolynomialModel.fit(body, degree=2, samples=300)
    index = body.joint_index()

    def estimate(arm_angle):
        ekf = GroupedJointAngleEKF(polynomial, body.joint_lower, body.joint_upper, body.calibration_vector(),
                                   body.muscle_groups())
        q = body.calibration_vector()
        q[index['right_knee_flexion']] = 0.6
        q[index['right_elbow_pitch']] = arm_angle
        for k in range(30):
            result = ekf.step(k * DT_NS, polynomial.lengths(q), np.zeros(116))
        return ekf, result[0]

    ekf, still = estimate(0.0)
    _, moved = estimate(-1.0)
    assert len(ekf.filters) == 6
    leg = [index[j] for j in body.joint_names if j.startswith('right_') and
           j.split('_', 1)[1] in ('hip_flexion', 'knee_flexion', 'ankle_dorsiflexion')]
    np.testing.assert_array_equal(still[leg], moved[leg])
    assert still[index['right_knee_flexion']] == pytest.approx(0.6, abs=0.02)
    assert moved[index['right_elbow_pitch']] == pytest.approx(-1.0, abs=0.05)

    description, elbow_polynomial = load_description('elbow'), MusclePolynomialModel.fit('elbow')
    plain = make_filter(description, elbow_polynomial)
    grouped = GroupedJointAngleEKF(elbow_polynomial, description.joint_lower, description.joint_upper,
                                   description.calibration_vector(), description.muscle_groups())
    lengths = GeometricModel(description).muscle_lengths(np.array([-0.5]))
    for k in range(5):
        # The same filter, but the plain one sums in numpy's order and the grouped one in its compiled
        # kernel's: 2.2e-16 rad apart on an AVX-512 machine, where OpenBLAS sums in another order.
        np.testing.assert_allclose(plain.step(k * DT_NS, lengths, np.zeros(3))[0],
                                   grouped.step(k * DT_NS, lengths, np.zeros(3))[0], rtol=0, atol=1e-12)
