"""Every elbow muscle keeps its anatomical role over the description's whole elbow range (issue 28): the
flexors' moment arm dl/dtheta stays positive (flexion, negative angles, shortens them) and the triceps' stays
negative, in the geometric model (its analytic Jacobian) and in the actual robot (MuJoCo's ten_J) at every
model-error scale. Expected values: the planar hand calculation below, and MuJoCo."""

import numpy as np
import pytest

from kengoro_description import GeometricModel, load_description
from kengoro_description.model_error import actual_paths

ROBOTS = ('elbow', 'arm')
FLEXORS = ('brachialis', 'biceps_brachii')
EXTENSORS = ('triceps_brachii',)
SCALES = (0.0, 0.25, 0.5, 1.0)   # 0: the actual robot is the geometric model


def elbow_sweep(description, step_deg=1.0):
    """Postures (rad) at the calibration posture but for the elbow, over its whole range; the angles (deg)."""
    joint = description.joint_index()['elbow_pitch']
    lower, upper = np.degrees(description.joint_lower[joint]), np.degrees(description.joint_upper[joint])
    degrees = np.append(np.arange(lower, upper, step_deg), upper)
    postures = np.tile(description.calibration_vector(), (len(degrees), 1))
    postures[:, joint] = np.radians(degrees)
    return postures, degrees


def planar_moment_arm(relay_xz, insertion_xz, theta):
    """dl/dtheta (m/rad) of a straight wire from a point fixed to the humerus (x, z relative to the elbow
    axis, m) to a point on the forearm, the forearm turned by theta (rad) about y: with I = R(theta) I0,
    dI/dtheta = (I_z, -I_x), so dl/dtheta = (P_z I_x - P_x I_z) / |I - P|."""
    x, z = insertion_xz
    ix, iz = x * np.cos(theta) + z * np.sin(theta), -x * np.sin(theta) + z * np.cos(theta)
    px, pz = relay_xz
    return (pz * ix - px * iz) / np.hypot(ix - px, iz - pz)


@pytest.mark.parametrize('robot', ROBOTS)
def test_the_geometric_model_keeps_every_elbow_muscle_in_its_role(robot):
    description = load_description(robot)
    model = GeometricModel(description)
    postures, degrees = elbow_sweep(description)
    joint = description.joint_index()['elbow_pitch']
    arms = np.array([model.muscle_jacobian(q)[:, joint] for q in postures])
    muscles = description.muscle_index()
    for name in FLEXORS:
        assert arms[:, muscles[name]].min() > 0.003, (name, degrees[np.argmin(arms[:, muscles[name]])])
    for name in EXTENSORS:
        # The triceps' smallest moment arm is at the flexion stop, 8.7 mm/rad (below); without its relay
        # over the olecranon fossa it crossed zero at -112 deg and flexed the elbow beyond.
        assert arms[:, muscles[name]].max() < -0.008, (name, degrees[np.argmax(arms[:, muscles[name]])])


@pytest.mark.parametrize('robot', ROBOTS)
def test_the_triceps_moment_arm_is_the_hand_calculation(robot):
    """The model's triceps crosses the elbow on its relay (humerus -0.042, 0, -0.273: 0.027 m above the
    axis) to the olecranon (forearm -0.045, 0, 0.015); by hand at the flexion stop (-145 deg):
    I = (0.028258, -0.038098), |I - P| = 0.095781 m, dl/dtheta = -0.00083715 / 0.095781 = -8.740 mm/rad."""
    description = load_description(robot)
    model = GeometricModel(description)
    postures, degrees = elbow_sweep(description, 5.0)
    joint = description.joint_index()['elbow_pitch']
    triceps = description.muscle_index()['triceps_brachii']
    ours = np.array([model.muscle_jacobian(q)[triceps, joint] for q in postures])
    expected = planar_moment_arm((-0.042, 0.027), (-0.045, 0.015), np.radians(degrees))
    np.testing.assert_allclose(ours, expected, atol=1e-12)
    assert ours[0] == pytest.approx(-0.008740, abs=1e-6)


def test_the_straight_triceps_of_the_paper_crosses_the_axis_at_minus_112_deg():
    """Why the relay: the start and end points alone give a line through the elbow axis at -111.6 deg (by
    the same hand calculation), beyond which that triceps flexes."""
    degrees = np.arange(-145.0, 5.01, 0.1)
    arms = planar_moment_arm((-0.010, 0.18), (-0.045, 0.015), np.radians(degrees))
    crossing = degrees[np.nonzero(np.diff(np.sign(arms)))[0]]
    assert crossing == pytest.approx([-111.6], abs=0.15)
    assert arms[0] > 0.02                   # +21 mm/rad at the stop: a flexor


@pytest.mark.parametrize('scale', SCALES)
@pytest.mark.parametrize('robot', ROBOTS)
def test_the_actual_robot_keeps_every_elbow_muscle_in_its_role(robot, scale):
    """MuJoCo's moment arms of the actual robot (the triceps on its relay and over the elbow cover)."""
    description = load_description(robot)
    postures, degrees = elbow_sweep(description)
    _, moments = actual_paths(description, postures, scale)
    arms = moments[:, :, description.joint_index()['elbow_pitch']]
    muscles = description.muscle_index()
    for name in FLEXORS:
        assert arms[:, muscles[name]].min() > 0.003, (name, degrees[np.argmin(arms[:, muscles[name]])])
    for name in EXTENSORS:
        assert arms[:, muscles[name]].max() < -0.004, (name, degrees[np.argmax(arms[:, muscles[name]])])
