"""The posture servo's integral shift of the target, with hand-calculated numbers."""

import math

import numpy as np
import pytest

from aic_controller.posture_servo import POSTURE_SERVO_LIMIT, PostureServo
from kengoro_description import MusclePolynomialModel, load_description

LOWER, UPPER = np.array([-1.0, -1.0]), np.array([1.0, 1.0])


def test_a_constant_error_integrates_at_the_rate():
    servo = PostureServo(rate=2.0, limit=0.5, lower=LOWER, upper=UPPER)
    target, theta = np.array([0.2, -0.1]), np.array([0.1, -0.1])   # 0.1 rad short on joint 0
    for _ in range(100):
        shifted = servo.step(target, theta, 0.002)
    # 100 ticks of 2 ms: 2/s * 0.1 rad * 0.2 s = 0.04 rad; joint 1 has no error and no shift.
    np.testing.assert_allclose(shifted, [0.24, -0.1], atol=1e-12)


def test_the_shift_stops_at_its_limit_and_inside_the_joint_range():
    servo = PostureServo(rate=10.0, limit=0.3, lower=LOWER, upper=UPPER)
    for _ in range(1000):
        shifted = servo.step([0.0, 0.9], [-0.5, 0.5], 0.01)
    # joint 0: the limit (0.3 rad); joint 1: the range's upper end, 0.1 rad above the command.
    np.testing.assert_allclose(shifted, [0.3, 1.0], atol=1e-12)
    # No wind-up: once the estimate is past the command, the shift falls at once, from what it uses.
    shifted = servo.step([0.0, 0.9], [0.5, 1.3], 0.01)
    np.testing.assert_allclose(shifted, [0.3 - 10.0 * 0.5 * 0.01, 1.0 - 10.0 * 0.4 * 0.01], atol=1e-12)


def test_a_sag_decays_as_exp_minus_rate_t():
    """A quasi-static joint that settles a fixed sag below what it is given (theta = shifted - sag)."""
    rate, dt, sag = 2.0, 0.002, 0.2
    servo = PostureServo(rate=rate, limit=0.5, lower=LOWER, upper=UPPER)
    target = np.array([0.3, 0.0])
    theta = target - sag
    errors = []
    for _ in range(1000):   # 2 s
        theta = servo.step(target, theta, dt) - sag
        errors.append(target[0] - theta[0])
    # Discrete: error_n = sag (1 - rate dt)^n; after 1/rate s (250 ticks) close to sag / e.
    assert errors[249] == pytest.approx(sag * (1 - rate * dt) ** 250, rel=1e-9)
    assert errors[249] == pytest.approx(sag / math.e, rel=0.01)
    assert abs(errors[-1]) < sag * math.exp(-rate * 2.0) * 1.01


def test_off_gives_the_command_unchanged():
    servo = PostureServo(rate=0.0, limit=POSTURE_SERVO_LIMIT, lower=LOWER, upper=UPPER)
    assert not servo.enabled
    np.testing.assert_array_equal(servo.step([0.2, 0.3], [0.0, 0.0], 0.01), [0.2, 0.3])


def test_the_default_limit_keeps_the_asked_tension_inside_the_module():
    """k |G| limit, over the arm's moment arms at the calibration posture, against the module's range above
    T_bias (kengoro_description's module), k the paper's 10 kgf/cm computed here."""
    description = load_description('arm')
    jacobian = MusclePolynomialModel.fit(description).jacobian(description.calibration_vector())
    k = 10.0 * 9.80665 / 0.01
    asked = k * np.abs(jacobian).max() * POSTURE_SERVO_LIMIT
    module = description.module
    assert asked < module.tension_limit - module.bias_tension


def test_refuses_negative_gains():
    with pytest.raises(ValueError):
        PostureServo(rate=-1.0, limit=0.1, lower=LOWER, upper=UPPER)
    with pytest.raises(ValueError):
        PostureServo(rate=1.0, limit=-0.1, lower=LOWER, upper=UPPER)


def test_a_refused_shift_keeps_the_previous_one():
    """``usable`` refuses postures beyond 0.25 rad on joint 0: the shift stops where it last was usable."""
    servo = PostureServo(rate=10.0, limit=0.5, lower=LOWER, upper=UPPER)
    for _ in range(100):
        shifted = servo.step([0.0, 0.0], [-0.3, 0.0], 0.01, usable=lambda p: p[0] <= 0.25)
    # Steps of 10/s * 0.3 rad * 10 ms = 0.03 rad: 0.24 is the last usable one.
    np.testing.assert_allclose(shifted, [0.24, 0.0], atol=1e-12)
