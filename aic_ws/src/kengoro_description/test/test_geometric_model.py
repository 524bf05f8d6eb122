"""The geometric model against MuJoCo's own tendon lengths, and the actual robot's model error."""

import mujoco
import numpy as np
import pytest
from tendon_probe import mujoco_lengths

from kengoro_description import GeometricModel, build_mjcf, load_description
from kengoro_description.mjcf import attachment_offsets


@pytest.fixture(scope='module')
def elbow():
    return load_description('elbow')


def sweep(description, n=181):
    lower, upper = description.joint_lower, description.joint_upper
    return np.linspace(lower, upper, n)


def test_geometric_model_equals_mujoco_tendons_of_the_geometric_mjcf(elbow):
    gm = GeometricModel(elbow)
    postures = sweep(elbow)
    lengths, moments = mujoco_lengths(build_mjcf(elbow, 'geometric'), postures)
    ours = np.array([gm.muscle_lengths(q) for q in postures])
    jac = np.array([gm.muscle_jacobian(q) for q in postures])
    assert np.max(np.abs(ours - lengths)) < 1e-9
    assert np.max(np.abs(jac - moments)) < 1e-9


@pytest.mark.parametrize('model', ['elbow', 'arm', 'body'])
def test_holding_torque_is_mujocos_gravity_force(model):
    # MuJoCo's qfrc_bias at zero velocity is the generalised force that cancels gravity.
    description = load_description(model)
    gm = GeometricModel(description)
    mj = mujoco.MjModel.from_xml_string(build_mjcf(description, 'geometric'))
    data = mujoco.MjData(mj)
    addresses = [mj.jnt_dofadr[mj.joint(name).id] for name in description.joint_names]
    qpos_addresses = [mj.jnt_qposadr[mj.joint(name).id] for name in description.joint_names]
    rng = np.random.default_rng(4)
    for q in rng.uniform(description.joint_lower, description.joint_upper, (20, len(addresses))):
        data.qpos[:] = mj.qpos0
        data.qpos[qpos_addresses] = q
        data.qvel[:] = 0.0
        mujoco.mj_forward(mj, data)
        expected = data.qfrc_bias[addresses]
        assert np.max(np.abs(gm.holding_torque(q) - expected)) < 1e-9 * max(1.0, np.max(np.abs(expected)))
    assert np.max(np.abs(expected)) > 0.5                  # the robot's weight acts on its joints


def test_jacobian_is_the_derivative_of_the_lengths(elbow):
    gm = GeometricModel(elbow)
    q = np.array([-0.7])
    h = 1e-6
    numeric = (gm.muscle_lengths(q + h) - gm.muscle_lengths(q - h)) / (2 * h)
    np.testing.assert_allclose(gm.muscle_jacobian(q)[:, 0], numeric, atol=1e-8)


def test_flexion_shortens_the_flexors_and_lengthens_the_triceps(elbow):
    gm = GeometricModel(elbow)
    straight, flexed = gm.muscle_lengths([0.0]), gm.muscle_lengths([-np.pi / 2])
    index = elbow.muscle_index()
    assert flexed[index['triceps_brachii']] - straight[index['triceps_brachii']] > 0.04
    assert straight[index['brachialis']] - flexed[index['brachialis']] > 0.04
    assert straight[index['biceps_brachii']] - flexed[index['biceps_brachii']] > 0.04


def test_zero_model_error_gives_the_geometric_robot(elbow):
    postures = sweep(elbow, 37)
    geometric, _ = mujoco_lengths(build_mjcf(elbow, 'geometric'), postures)
    actual, _ = mujoco_lengths(build_mjcf(elbow, 'actual', model_error_scale=0.0), postures)
    assert np.max(np.abs(actual - geometric)) < 1e-12


def test_actual_robot_error_grows_with_flexion(elbow):
    """Calibrated at 0 rad, the actual triceps (wrapping over the elbow cover) is longer than the model
    by more the further the elbow flexes: the error the paper's elbow experiment shows. By hand, in the
    plane: from the relay P (x, z = -0.042, 0.027 m about the axis, |P| = 49.93 mm) to the olecranon I
    (-0.045, 0.015 turned by theta, |I| = 47.43 mm) the wire wraps the 41 mm cover once the angle between
    P and I exceeds acos(41/49.93) + acos(41/47.43) = 34.80 + 30.21 deg; its length is then
    sqrt(|P|^2 - r^2) + sqrt(|I|^2 - r^2) + r * (wrap angle) = 28.49 + 23.85 mm + arc, against the straight
    |I - P|: no excess down to -50.7 deg, 3.58 mm at -90, 12.22 mm at -120, 24.05 mm at -145 deg."""
    postures = np.radians([[0.0], [-30.0], [-60.0], [-90.0], [-120.0], [-145.0]])
    geometric, _ = mujoco_lengths(build_mjcf(elbow, 'geometric'), postures)
    actual, _ = mujoco_lengths(build_mjcf(elbow, 'actual'), postures)
    error = (actual - actual[0]) - (geometric - geometric[0])
    triceps = error[:, elbow.muscle_index()['triceps_brachii']]
    assert np.all(np.diff(triceps[1:]) > 0)
    # Within 2 mm: the attachment offsets (3 mm per axis, seeded) move both ends (measured within 1.2 mm).
    np.testing.assert_allclose(triceps[1:], [0.0, 0.00018, 0.00358, 0.01222, 0.02405], atol=0.002)
    assert np.max(np.abs(error)) < 0.05


def test_attachment_offsets_are_seeded_and_scaled(elbow):
    a = attachment_offsets(elbow, 1.0)
    b = attachment_offsets(elbow, 1.0)
    half = attachment_offsets(elbow, 0.5)
    for name in elbow.muscle_names:
        np.testing.assert_array_equal(a[name], b[name])
        np.testing.assert_allclose(half[name], 0.5 * a[name])
    spread = np.concatenate([a[n].ravel() for n in elbow.muscle_names])
    assert 0.0005 < np.std(spread) < 0.01


@pytest.mark.parametrize('variant', ['geometric', 'actual'])
def test_no_muscle_length_jumps_over_the_joint_range(elbow, variant):
    """A wrapping side flip shows as a jump in length; a sweep at 0.25 deg steps must be smooth."""
    postures = sweep(elbow, 721)
    lengths, _ = mujoco_lengths(build_mjcf(elbow, variant), postures)
    step = np.abs(np.diff(lengths, axis=0))
    # The largest moment arm is about 5 cm: 0.25 deg moves a wire by at most ~0.25 mm.
    assert np.max(step) < 0.0004


def test_description_rejects_unknown_joints():
    from importlib import resources

    import yaml

    from kengoro_description.description import parse_description
    data = yaml.safe_load(resources.files('kengoro_description').joinpath('models', 'elbow.yaml').read_text())
    data['muscles'][0]['joints'] = ['wrist_roll']
    with pytest.raises(ValueError, match='unknown joints'):
        parse_description(data)


@pytest.mark.parametrize('variant', ['geometric', 'actual'])
def test_mjcf_joint_ranges_are_the_description_ranges_in_rad(elbow, variant):
    model = mujoco.MjModel.from_xml_string(build_mjcf(elbow, variant))
    for joint in elbow.joints:
        np.testing.assert_allclose(model.jnt_range[model.joint(joint.name).id], joint.range, atol=1e-9)
