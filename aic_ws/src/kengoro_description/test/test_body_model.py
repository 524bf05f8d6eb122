"""The full body (models/body.yaml, composed from the arm and leg models): 116 muscles in the documented
table, the left side the mirror of the right, the arm and leg parts unchanged inside the body, independent
muscle groups, the floating pelvis hanging from the bar, and the bias tensions roughly balanced."""

import copy
import re
from pathlib import Path

import mujoco
import numpy as np
import pytest

from kengoro_description import GeometricModel, build_mjcf
from kengoro_description.compose import expand
from kengoro_description.description import load_description, load_raw, parse_description
from kengoro_description.muscle_polynomial import MusclePolynomialModel
from kengoro_description.muscle_table import muscle_table, region

DOCS = Path(__file__).resolve().parents[4] / 'docs' / 'body_model.md'
T_BIAS = 2.0 * 9.80665


@pytest.fixture(scope='module')
def body():
    return load_description('body')


@pytest.fixture(scope='module')
def gm(body):
    return GeometricModel(body)


def test_116_muscles_by_region(body):
    assert len(body.muscles) == 116 and len(body.joints) == 32
    regions = [region(m.name, m.joints) for m in body.muscles]
    counts = {r: regions.count(r) for r in set(regions)}
    assert counts == {'right arm': 18, 'left arm': 18, 'right leg': 26, 'left leg': 26, 'trunk': 16, 'neck': 12}
    assert sum(b.mass for b in body.bodies) == pytest.approx(56.0)


def test_the_documented_table_is_the_description(body):
    """docs/body_model.md's muscle table, row by row, is the description's (names, order, joints, routes)."""
    text = DOCS.read_text()
    start = text.index('| # | region | muscle |')
    documented = text[start:].split('\n\n')[0].strip()
    assert documented == muscle_table(body)


def _mirror_posture(body, q):
    """The joint vector with every left_ joint set to its right_ twin's angle (the midline joints 0)."""
    index = body.joint_index()
    out = np.zeros_like(q)
    for name, i in index.items():
        if name.startswith('right_'):
            out[i] = q[i]
            out[index['left_' + name[len('right_'):]]] = q[i]
    return out


def test_left_side_is_the_mirror_of_the_right(body, gm):
    rng = np.random.default_rng(3)
    index = body.muscle_index()
    pairs = [(index[n], index['left_' + n[len('right_'):]]) for n in body.muscle_names if n.startswith('right_')]
    assert len(pairs) == 58
    for _ in range(20):
        q = _mirror_posture(body, rng.uniform(body.joint_lower, body.joint_upper))
        lengths = gm.muscle_lengths(q)
        right, left = zip(*pairs)
        np.testing.assert_allclose(lengths[list(left)], lengths[list(right)], atol=1e-12)
    # A positive angle is the mirrored motion on both sides: both deltoids (middle) shorten as their arm
    # abducts, both tibialis anterior as their foot dorsiflexes.
    jacobian = gm.muscle_jacobian(body.calibration_vector())
    joints = body.joint_index()
    for side in ('right_', 'left_'):
        assert jacobian[index[side + 'deltoid_middle'], joints[side + 'shoulder_abduction']] < -0.01
        assert jacobian[index[side + 'tibialis_anterior'], joints[side + 'ankle_dorsiflexion']] < -0.02


@pytest.mark.parametrize('part', ['arm', 'leg'])
def test_parts_keep_their_geometry_inside_the_body(body, gm, part):
    """The right arm's and right leg's muscle lengths in the body equal those of the standalone model at the
    same joint angles (the shared thorax is only moved, not changed)."""
    alone = load_description(part)
    alone_gm = GeometricModel(alone)
    rng = np.random.default_rng(5)
    body_index, muscle_index = body.joint_index(), body.muscle_index()
    rows = [muscle_index['right_' + n] for n in alone.muscle_names]
    for _ in range(10):
        q_part = rng.uniform(alone.joint_lower, alone.joint_upper)
        q = body.calibration_vector()
        for name, value in zip(alone.joint_names, q_part):
            q[body_index['right_' + name]] = value
        np.testing.assert_allclose(gm.muscle_lengths(q)[rows], alone_gm.muscle_lengths(q_part), atol=1e-12)


def test_muscle_groups_are_independent(body):
    groups = body.muscle_groups()
    assert sorted((len(j), len(m)) for j, m in groups) == sorted(
        [(3, 16), (3, 12), (7, 18), (7, 18), (6, 26), (6, 26)])
    group_of_joint = {j: g for g, (joints, _) in enumerate(groups) for j in joints}
    index = body.joint_index()
    for g, (_, muscles) in enumerate(groups):
        for i in muscles:
            assert {group_of_joint[index[j]] for j in body.muscles[i].joints} == {g}
    assert sorted(np.concatenate([m for _, m in groups]).tolist()) == list(range(116))


def test_polynomial_fit_per_group_matches_the_whole_fit_of_a_part():
    """Fitting per group samples each group over its own joints: the arm inside the body fits like the arm
    alone (same samples, same coefficients)."""
    body = load_description('body')
    arm = load_description('arm')
    fitted_body = MusclePolynomialModel.fit(body, degree=2, samples=300)
    fitted_arm = MusclePolynomialModel.fit(arm, degree=2, samples=300)
    index = {j: i for i, j in enumerate(arm.joint_names)}
    q_arm = np.radians([10, 5, 30, 60, 10, -20, -40])
    q = body.calibration_vector()
    for name in arm.joint_names:
        q[body.joint_index()['right_' + name]] = q_arm[index[name]]
    rows = [body.muscle_index()['right_' + n] for n in arm.muscle_names]
    np.testing.assert_allclose(fitted_body.lengths(q)[rows], fitted_arm.lengths(q_arm), atol=1e-9)


def test_hands_hold_the_bar_and_the_pelvis_floats(body):
    model = mujoco.MjModel.from_xml_string(build_mjcf(body, 'actual'))
    data = mujoco.MjData(model)
    assert model.nq == 32 + 7 and model.neq == 2
    address = [model.joint(n).qposadr[0] for n in body.joint_names]
    data.qpos[address] = body.calibration_vector()
    mujoco.mj_forward(model, data)
    for hand in ('right_hand', 'left_hand'):
        np.testing.assert_allclose(data.site(f'grasp_{hand}').xpos, data.site(f'bar_{hand}').xpos, atol=1e-6)
    # Hanging from the bar, the hands are above and outside the shoulders, 0.76 m apart (0.68 m in the
    # geometric model: the actual scapula turns about its shifted centre and carries the arm out).
    right, left = data.site('grasp_right_hand').xpos, data.site('grasp_left_hand').xpos
    assert left[1] - right[1] == pytest.approx(0.76, abs=0.01)
    assert right[2] > data.body('right_humerus').xpos[2] + 0.5


def test_bias_tensions_are_roughly_balanced(body, gm):
    """With every muscle at T_bias (an inhibited muscle's tension) no joint is pushed by more than 3 N m at
    the hanging posture: the agonists' stiffness holds against it (a leg with six plantarflexors against one
    dorsiflexor drove every foot to its stop)."""
    jacobian = gm.muscle_jacobian(body.calibration_vector())
    torque = -jacobian.T @ np.full(len(body.muscles), T_BIAS)
    joints = [j for j in body.joint_names if not re.search('scapula|shoulder', j)]
    index = body.joint_index()
    worst = max(joints, key=lambda j: abs(torque[index[j]]))
    assert abs(torque[index[worst]]) < 3.0, worst


def test_compose_refuses_a_part_not_attached_by_a_shared_body():
    data = copy.deepcopy(load_raw('body'))
    data['parts'][0]['shared_bodies'] = {}
    with pytest.raises(ValueError, match='root body thorax must be a shared body'):
        expand(data, load_raw)
    data = copy.deepcopy(load_raw('body'))
    data['parts'][1]['prefix'] = 'right_'
    with pytest.raises(ValueError, match='given twice'):
        parse_description(data)
