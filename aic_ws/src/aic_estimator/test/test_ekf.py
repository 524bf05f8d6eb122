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
    # lengths of a posture beyond the upper limit (overextension by 0.2 rad), moving further out
    q = np.array([upper + 0.2])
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
