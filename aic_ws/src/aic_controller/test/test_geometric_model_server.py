"""The geometric model server's answer (plain function, a stand-in response object)."""

import math
from types import SimpleNamespace

import numpy as np

from aic_controller.geometric_model_server_node import answer_request
from kengoro_description import GeometricModel, load_description


def ask(names, positions):
    description = load_description('elbow')
    response = SimpleNamespace()
    error = answer_request(description, GeometricModel(description), names, positions, response)
    return error, response


def test_exact_lengths_and_jacobian():
    description = load_description('elbow')
    geometric = GeometricModel(description)
    error, response = ask(['elbow_pitch'], [-np.pi / 2])
    assert error is None and response.success
    assert response.muscle_name == description.muscle_names
    np.testing.assert_array_equal(response.target_length, geometric.muscle_lengths([-np.pi / 2]))
    np.testing.assert_array_equal(response.jacobian, geometric.muscle_jacobian([-np.pi / 2]).ravel())
    assert response.jacobian_joint_name == ['elbow_pitch']


def test_unnamed_joint_is_calibration_posture():
    description = load_description('elbow')
    error, response = ask([], [])
    assert error is None
    np.testing.assert_array_equal(response.target_length,
                                  GeometricModel(description).muscle_lengths(description.calibration_vector()))


def test_bad_requests_refused():
    for names, positions in [(['wrist'], [0.0]), (['elbow_pitch'] * 2, [0.0, 0.0]), (['elbow_pitch'], []),
                             (['elbow_pitch'], [math.nan]), (['elbow_pitch'], [1.0])]:
        error, response = ask(names, positions)
        assert error and response.success is False and response.message == error
