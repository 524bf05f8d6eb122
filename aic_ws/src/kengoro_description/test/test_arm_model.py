"""The arm model (models/arm.yaml): smooth wire lengths in both MJCF variants, the geometric model against
MuJoCo, the muscles' anatomical actions and joint crossings, and the actual robot's model error."""

from importlib import resources

import mujoco
import numpy as np
import pytest
import yaml
from tendon_probe import TendonProbe

from kengoro_description import GeometricModel, build_mjcf
from kengoro_description.description import load_description, parse_description
from kengoro_description.model_error import actual_lengths, calibrated_error, model_error, workspace_samples

HUMERAL_HEAD_MUSCLES = ('deltoid_front', 'deltoid_middle', 'deltoid_back', 'supraspinatus')
"""The wires wrapping over the humeral head cover on the actual robot."""


def arm_data():
    """The parsed YAML of the arm model (a fresh copy, free to edit)."""
    return yaml.safe_load(resources.files('kengoro_description').joinpath('models', 'arm.yaml').read_text())


@pytest.fixture(scope='module')
def arm():
    return parse_description(arm_data())


@pytest.fixture(scope='module')
def gm(arm):
    return GeometricModel(arm)


def posture(arm, **degrees):
    """Joint vector (rad) with the named joints at the given angles (deg), the others at 0."""
    q = np.zeros(len(arm.joints))
    index = arm.joint_index()
    for name, value in degrees.items():
        q[index[name]] = np.radians(value)
    return q


SWEEP_STEPS = 400   # steps of 0.125 deg (scapula_elevation, _abduction) .. 0.375 deg (shoulder_abduction, elbow)
SWEEP_BASES = 10    # seeded random base postures, besides the zero posture


def length_jumps(description, variant):
    """Sweep every joint through its whole range in SWEEP_STEPS steps, from the zero posture and from
    SWEEP_BASES seeded random postures, and return every step at which a muscle length changes by more
    than a smooth path can: (muscle, joint, base index, angle (deg), step (m), bound (m)).

    The bound: a continuous length changes over a step dtheta by at most dtheta * max|dl/dtheta| along
    the step (mean value theorem). dl/dtheta is MuJoCo's own moment arm of the model being swept
    (ten_J, the derivative of the very length that is checked, wrapping included); its largest magnitude
    over the sweep, doubled as headroom for a peak between samples, plus 0.1 mm for moment arms near zero.
    Measured on arm.yaml (both variants): no step exceeds 1.00 x dtheta * max|dl/dtheta|, i.e. 0.46 of the
    bound; the largest step is 0.32 mm (latissimus_dorsi over scapula_elevation). A wrapping side flip is
    a jump no moment arm accounts for: the known bad biceps wrap (test below) jumps 1.5-45 mm in one step
    against bounds of 0.2-0.5 mm.
    """
    probe = TendonProbe(build_mjcf(description, variant, model_error_scale=1.0))
    lower, upper = description.joint_lower, description.joint_upper
    rng = np.random.default_rng(7)
    bases = [np.zeros(len(lower))] + list(rng.uniform(lower, upper, size=(SWEEP_BASES, len(lower))))
    jumps = []
    for b, base in enumerate(bases):
        for k, joint in enumerate(description.joint_names):
            angles = np.linspace(lower[k], upper[k], SWEEP_STEPS + 1)
            lengths, moments = [], []
            for angle in angles:
                q = base.copy()
                q[k] = angle
                length, jacobian = probe(q)
                lengths.append(length)
                moments.append(jacobian[:, k])
            step = np.abs(np.diff(lengths, axis=0))
            bound = 2.0 * (angles[1] - angles[0]) * np.max(np.abs(moments), axis=0) + 1e-4
            for s, i in zip(*np.nonzero(step > bound)):
                jumps.append((description.muscle_names[i], joint, b, float(np.degrees(angles[s])),
                              float(step[s, i]), float(bound[i])))
    return jumps


def describe(jumps, limit=8):
    return '; '.join(f'{muscle} jumps {step * 1e3:.1f} mm (bound {bound * 1e3:.2f} mm) at {joint} = '
                     f'{angle:.1f} deg from base posture {b}'
                     for muscle, joint, b, angle, step, bound in jumps[:limit])


@pytest.mark.parametrize('variant', ['geometric', 'actual'])
def test_no_muscle_length_jumps_over_any_joint_range(arm, variant):
    """No wrapping side flip (or any other discontinuity) anywhere in the sweeps."""
    jumps = length_jumps(arm, variant)
    assert not jumps, f'{variant}: {len(jumps)} length jumps: {describe(jumps)}'


def test_length_jump_check_catches_a_flipping_wrap():
    """The checker above is not blind: a biceps wrap over the humeral head with its side site in front
    (tried once, dropped) flips sides during shoulder motion, and is flagged, for the biceps only."""
    data = arm_data()
    data['actual_robot']['wraps'].append({'muscle': 'biceps_brachii', 'segment': 0,
                                          'obstacle': 'humeral_head_cover', 'side': [0.06, 0.0, 0.01]})
    jumps = length_jumps(parse_description(data), 'actual')
    assert {j[0] for j in jumps} == {'biceps_brachii'}, describe(jumps)
    assert 'shoulder_abduction' in {j[1] for j in jumps}
    assert max(j[4] for j in jumps) > 0.03                  # measured 45 mm in one step
    assert min(j[4] / j[5] for j in jumps) > 2.5            # every flagged step 2.9x its bound or more
    assert max(j[5] for j in jumps) < 0.001                 # bounds measured 0.2-0.5 mm


def test_geometric_mjcf_equals_the_geometric_model(arm, gm):
    probe = TendonProbe(build_mjcf(arm, 'geometric'))
    postures = np.random.default_rng(3).uniform(arm.joint_lower, arm.joint_upper, size=(200, len(arm.joints)))
    for q in postures:
        lengths, moments = probe(q)
        np.testing.assert_allclose(lengths, gm.muscle_lengths(q), rtol=0, atol=1e-9)
        np.testing.assert_allclose(moments, gm.muscle_jacobian(q), rtol=0, atol=1e-9)


# (muscle, joint, +1 if the muscle pulls the joint in its + direction, -1 if in its - direction).
# A muscle pulls a joint in + when contracting it turns the joint in +, i.e. when dl/dtheta < 0.
ACTIONS = [
    ('deltoid_middle', 'shoulder_abduction', +1),      # abduction
    ('supraspinatus', 'shoulder_abduction', +1),
    ('pectoralis_major', 'shoulder_abduction', -1),    # adduction
    ('teres_major', 'shoulder_abduction', -1),
    ('deltoid_front', 'shoulder_flexion', +1),         # flexion
    ('deltoid_back', 'shoulder_flexion', -1),          # extension
    ('latissimus_dorsi', 'shoulder_flexion', -1),
    ('subscapularis', 'shoulder_rotation', +1),        # internal rotation
    ('infraspinatus', 'shoulder_rotation', -1),        # external rotation
    ('teres_minor', 'shoulder_rotation', -1),
    ('trapezius_upper', 'scapula_elevation', +1),      # elevation
    ('levator_scapulae', 'scapula_elevation', +1),
    ('trapezius_lower', 'scapula_upward_rotation', +1),    # upward rotation
    ('serratus_anterior', 'scapula_upward_rotation', +1),
    ('levator_scapulae', 'scapula_upward_rotation', -1),   # downward rotation
    ('rhomboid', 'scapula_upward_rotation', -1),
    ('serratus_anterior', 'scapula_abduction', +1),    # protraction
    ('rhomboid', 'scapula_abduction', -1),             # retraction
    ('trapezius_lower', 'scapula_abduction', -1),
    ('biceps_brachii', 'elbow_pitch', -1),             # elbow flexion (elbow_pitch negative)
    ('triceps_brachii', 'elbow_pitch', +1),            # elbow extension
]


def action_postures(arm):
    """The zero posture, four everyday postures, and 20 seeded postures within 15 % of each joint's range
    width around zero (inside the range)."""
    named = [posture(arm),
             posture(arm, shoulder_abduction=45, scapula_upward_rotation=15),
             posture(arm, shoulder_flexion=45, scapula_abduction=10, scapula_upward_rotation=10),
             posture(arm, elbow_pitch=-90, shoulder_rotation=30, shoulder_flexion=20),
             posture(arm, scapula_elevation=15, scapula_abduction=-10, shoulder_rotation=-30,
                     shoulder_abduction=-10)]
    lower, upper = arm.joint_lower, arm.joint_upper
    width = upper - lower
    near = np.random.default_rng(5).uniform(-0.15 * width, 0.15 * width, size=(20, len(lower)))
    return named + list(np.clip(near, lower, upper))


def test_muscles_have_their_anatomical_actions(arm, gm):
    """Each action holds with a moment arm of at least 1.5 mm at every one of these postures (smallest
    measured: teres_major adducting, 9.5 mm at a seeded posture; at zero: biceps on the elbow, 19 mm)."""
    muscles, joints = arm.muscle_index(), arm.joint_index()
    failures = []
    for n, q in enumerate(action_postures(arm)):
        jacobian = gm.muscle_jacobian(q)
        for muscle, joint, direction in ACTIONS:
            pull = -direction * jacobian[muscles[muscle], joints[joint]]   # -dl/dtheta, signed by action
            if pull < 0.0015:
                failures.append(f'{muscle} on {joint} at posture {n} (deg {np.round(np.degrees(q))}): '
                                f'dl/dtheta = {jacobian[muscles[muscle], joints[joint]] * 1e3:+.1f} mm/rad')
    assert not failures, '\n'.join(failures)


def test_each_muscle_crosses_exactly_its_listed_joints(arm, gm):
    postures = np.random.default_rng(4).uniform(arm.joint_lower, arm.joint_upper, size=(200, len(arm.joints)))
    jacobians = np.abs([gm.muscle_jacobian(q) for q in postures])      # postures x muscles x joints
    joints = arm.joint_index()
    for i, muscle in enumerate(arm.muscles):
        for joint, k in joints.items():
            largest = jacobians[:, i, k].max()
            if joint in muscle.joints:
                # smallest measured: trapezius_upper on scapula_upward_rotation, 12.7 mm
                assert largest > 0.005, f'{muscle.name} lists {joint} but its moment arm peaks at {largest} m'
            else:
                assert largest < 1e-12, f'{muscle.name} does not list {joint} but has a moment arm of {largest} m'


def test_actual_robot_differs_from_the_model_over_the_humeral_head(arm):
    report = model_error(arm, samples=2000)
    for name in HUMERAL_HEAD_MUSCLES:
        assert report[name]['max_abs'] > 0.001, f'{name}: {report[name]}'   # measured 5.0-7.9 mm
    # The elbow cover: 24.05 mm at the flexion stop by hand (test_geometric_model's calculation of the
    # elbow, the same triceps), measured 24.4 mm with the attachment offsets.
    assert report['triceps_brachii']['max_abs'] > 0.02
    # The 1 mm is not the attachment offsets alone: the head wrap by itself (actual robot with and
    # without the wraps, both calibrated at the zero posture) lengthens each of these wires by more than
    # 3 mm somewhere (measured 3.5 deltoid_back .. 9.3 mm supraspinatus) and never shortens one by
    # more than 0.1 mm (a wrapped path is never shorter than the straight one; calibration shifts it).
    no_wraps = arm_data()
    no_wraps['actual_robot']['wraps'] = []
    postures = np.vstack([arm.calibration_vector(), workspace_samples(arm, 2000)])
    wrapped = actual_lengths(arm, postures)
    straight = actual_lengths(parse_description(no_wraps), postures)
    effect = (wrapped - wrapped[0]) - (straight - straight[0])
    muscles = arm.muscle_index()
    for name in HUMERAL_HEAD_MUSCLES:
        column = effect[:, muscles[name]]
        assert column.max() > 0.003, f'{name}: the head wrap adds at most {column.max() * 1e3:.2f} mm'
        assert column.min() > -0.0001, f'{name}: the head wrap shortens it by {-column.min() * 1e3:.2f} mm'


def test_model_error_grows_with_the_range_of_motion(arm):
    """The same seeded postures at 30 % of the way from the calibration posture (zero) towards them,
    i.e. sampled from the inner 30 % of each range about the calibration posture, against the full
    ranges. Measured max over all muscles: 25.3 mm inner (infraspinatus), 50.7 mm full (pectoralis_major)."""
    full = workspace_samples(arm, 2000)
    calibration = arm.calibration_vector()
    inner = calibration + 0.3 * (full - calibration)
    assert np.all(inner >= arm.joint_lower) and np.all(inner <= arm.joint_upper)
    error_full = np.abs(calibrated_error(arm, full)).max(axis=0)
    error_inner = np.abs(calibrated_error(arm, inner)).max(axis=0)
    report = model_error(arm, samples=2000)
    np.testing.assert_allclose(error_full, [report[n]['max_abs'] for n in arm.muscle_names], atol=1e-12)
    for i, name in enumerate(arm.muscle_names):
        assert error_full[i] > error_inner[i], (f'{name}: {error_inner[i] * 1e3:.2f} mm inner, '
                                                f'{error_full[i] * 1e3:.2f} mm full')
    muscles = arm.muscle_index()
    for name in HUMERAL_HEAD_MUSCLES:      # measured ratios 2.5 (deltoid_back) .. 38 (deltoid_middle)
        i = muscles[name]
        assert error_full[i] > 2.0 * error_inner[i], (f'{name}: {error_inner[i] * 1e3:.2f} mm inner, '
                                                      f'{error_full[i] * 1e3:.2f} mm full')
    for name in ('subscapularis', 'infraspinatus'):   # measured ratios 2.6 and 1.6 (guides under the head)
        i = muscles[name]
        assert error_full[i] > 1.4 * error_inner[i], (f'{name}: {error_inner[i] * 1e3:.2f} mm inner, '
                                                      f'{error_full[i] * 1e3:.2f} mm full')


def test_rotator_cuff_guides_lengthen_the_wires_as_the_arm_abducts(arm):
    """The subscapularis and infraspinatus run under the humeral head on the actual robot (guides on the
    humerus): their error is small near the hanging arm and grows to centimetres as the arm abducts, the
    large subscapularis error the paper reports. Measured at 90 deg abduction: subscapularis 26 mm,
    infraspinatus 30 mm; at 120 deg with the scapula at 60: 31 and 29 mm (the model's infraspinatus
    relay over the back of the head turns with the arm as the guide does, so its error stops growing)."""
    postures = np.array([posture(arm, shoulder_abduction=a) for a in (5.0, 45.0, 90.0, 120.0)])
    error = calibrated_error(arm, postures)
    muscles = arm.muscle_index()
    for name in ('subscapularis', 'infraspinatus'):
        column = error[:, muscles[name]] * 1e3
        assert abs(column[0]) < 3.0 and column[2] > 15.0, f'{name}: {np.round(column, 1)} mm'
        assert np.all(np.diff(column[:3]) > 0), f'{name}: {np.round(column, 1)} mm'
        assert column[3] > 0.9 * column[2], f'{name}: {np.round(column, 1)} mm'
    # The guides, not the offsets or wraps, make it: without them the error stays within a few mm.
    no_guides = arm_data()
    no_guides['actual_robot']['guides'] = []
    error = calibrated_error(parse_description(no_guides), postures)
    assert np.abs(error[:, [muscles['subscapularis'], muscles['infraspinatus']]]).max() < 0.003


@pytest.mark.parametrize('guide, message', [
    ({'muscle': 'supinator', 'segment': 0, 'body': 'humerus', 'pos': [0, 0, 0]}, 'unknown muscle'),
    ({'muscle': 'subscapularis', 'segment': 1, 'body': 'humerus', 'pos': [0, 0, 0]}, 'no segment 1'),
    ({'muscle': 'subscapularis', 'segment': 0, 'body': 'ulna', 'pos': [0, 0, 0]}, 'unknown body'),
])
def test_description_rejects_a_guide_it_cannot_place(guide, message):
    data = arm_data()
    data['actual_robot']['guides'] = [guide]
    with pytest.raises(ValueError, match=message):
        parse_description(data)


def test_guides_are_via_points_of_the_actual_wire_only(arm):
    actual = build_mjcf(arm, 'actual')
    assert '<site site="subscapularis_g0_0"/>' in actual
    assert 'subscapularis_g0_0' not in build_mjcf(arm, 'geometric')
    assert 'subscapularis_g0_0' not in build_mjcf(arm, 'actual', model_error_scale=0.0)


def test_route_friction_is_on_the_actual_wires_only(arm):
    """The wire's sliding friction over its route (module route_friction, N) is a tendon frictionloss of
    the actual robot, scaled by model_error_scale; the geometric model and the elbow model have none."""
    assert arm.module.route_friction == pytest.approx(5.0)
    model = mujoco.MjModel.from_xml_string(build_mjcf(arm, 'actual'))
    np.testing.assert_allclose(model.tendon_frictionloss, 5.0)
    half = mujoco.MjModel.from_xml_string(build_mjcf(arm, 'actual', model_error_scale=0.5))
    np.testing.assert_allclose(half.tendon_frictionloss, 2.5)
    geometric = mujoco.MjModel.from_xml_string(build_mjcf(arm, 'geometric'))
    np.testing.assert_allclose(geometric.tendon_frictionloss, 0.0)
    elbow = load_description('elbow')
    np.testing.assert_allclose(mujoco.MjModel.from_xml_string(build_mjcf(elbow, 'actual')).tendon_frictionloss, 0.0)


@pytest.mark.parametrize('change, message', [
    ({'tension_limit': 600.0}, 'saturated load cell'),           # the limiter could not see 600 N
    ({'derating_start_temperature': 90.0}, 'temperatures must rise'),
])
def test_description_rejects_driver_protection_it_cannot_apply(change, message):
    data = arm_data()
    data['module'].update(change)
    with pytest.raises(ValueError, match=message):
        parse_description(data)


def test_actual_scapula_turns_about_the_midpoint_of_its_centre_path(arm):
    """The actual robot's upward-rotation hinge is halfway from the root of the scapular spine to the AC
    joint (the path of the scapula's instantaneous centre), the model's at the scapula's centre. The shift
    is what makes the girdle wires err: at 30 deg of upward rotation rhomboid, pectoralis_major and
    trapezius_upper are longer than the model says (measured 19.5, 22.1 and 18.5 mm); without it the
    attachment offsets alone leave them within 1 mm."""
    centre = (np.array([-0.02, 0.04, 0.03]) + np.array([0.09, -0.06, 0.06])) / 2
    for scale, expected in ((1.0, centre), (0.5, 0.5 * centre)):
        model = mujoco.MjModel.from_xml_string(build_mjcf(arm, 'actual', model_error_scale=scale))
        np.testing.assert_allclose(model.jnt_pos[model.joint('scapula_upward_rotation').id], expected)
    geometric = mujoco.MjModel.from_xml_string(build_mjcf(arm, 'geometric'))
    np.testing.assert_allclose(geometric.jnt_pos, 0.0)

    rotated = np.array([posture(arm, scapula_upward_rotation=30.0)])
    muscles = arm.muscle_index()
    names = ('rhomboid', 'pectoralis_major', 'trapezius_upper')
    error = calibrated_error(arm, rotated)[0, [muscles[n] for n in names]] * 1e3
    assert np.all(error > 15.0), f'{names}: {np.round(error, 1)} mm'
    fixed_centre = arm_data()
    fixed_centre['actual_robot']['joint_centres'] = []
    error = calibrated_error(parse_description(fixed_centre), rotated)[0, [muscles[n] for n in names]] * 1e3
    assert np.all(np.abs(error) < 1.0), f'{names}: {np.round(error, 1)} mm'


@pytest.mark.parametrize('centres, message', [
    ([{'joint': 'scapula_tilt', 'pos': [0, 0, 0]}], 'unknown joint'),
    ([{'joint': 'elbow_pitch', 'pos': [0, 0, 0]}] * 2, 'given twice'),
])
def test_description_rejects_a_joint_centre_it_cannot_place(centres, message):
    data = arm_data()
    data['actual_robot']['joint_centres'] = centres
    with pytest.raises(ValueError, match=message):
        parse_description(data)
