"""The antagonist inhibition formulas with numbers."""

import numpy as np
import pytest

from aic_controller.inhibition import (AntagonistInhibition, StiffnessRamp, joint_antagonist_value,
                                       muscle_antagonist_value, stiffness_targets)
from kengoro_description import MusclePolynomialModel, load_description

K = 9806.65


@pytest.fixture(scope='module')
def elbow():
    description = load_description('elbow')
    return description, MusclePolynomialModel.fit(description)


def test_jaic_sign_for_flexion_target(elbow):
    description, polynomial = elbow
    names = description.muscle_names
    theta, target = np.array([0.0]), np.array([-np.pi / 6])  # flex by 30 deg from straight
    s = joint_antagonist_value(polynomial.jacobian(theta), theta, target, 1e-3, np.zeros(3))
    assert s[names.index('brachialis')] < -0.01      # agonist: shortens while flexing
    assert s[names.index('biceps_brachii')] < -0.01  # agonist
    assert s[names.index('triceps_brachii')] > 0.03  # antagonist: lengthens
    # normalised: s is G itself times the unit direction -1
    np.testing.assert_allclose(s, -polynomial.jacobian(theta)[:, 0])
    k = stiffness_targets(s, K, 0.0)
    assert k[names.index('triceps_brachii')] == 0.0 and k[names.index('brachialis')] == K


def test_jaic_formula_two_joints():
    jacobian = np.array([[0.02, -0.01], [-0.03, 0.04]])
    s = joint_antagonist_value(jacobian, [0.0, 0.0], [0.3, 0.4], 1e-3, np.zeros(2))
    np.testing.assert_allclose(s, [0.02 * 0.6 - 0.01 * 0.8, -0.03 * 0.6 + 0.04 * 0.8])


def test_deadband_keeps_previous_decision():
    jacobian = np.array([[0.02], [-0.03]])
    previous = np.array([-0.5, 0.5])
    s = joint_antagonist_value(jacobian, [0.1], [0.1 + 5e-4], 1e-3, previous)
    np.testing.assert_array_equal(s, previous)
    s = joint_antagonist_value(jacobian, [0.1], [0.1 + 2e-3], 1e-3, previous)
    np.testing.assert_allclose(s, [0.02, -0.03])


def test_maic_rule():
    s = muscle_antagonist_value([0.20, 0.15, 0.30], [0.21, 0.15, 0.29])
    np.testing.assert_allclose(s, [-0.01, 0.0, 0.01])
    # wants to shorten -> agonist (k); exactly at target or wants to lengthen -> inhibited
    np.testing.assert_array_equal(stiffness_targets(s, K, 0.0), [K, 0.0, 0.0])


def test_threshold_switching():
    s = np.array([-0.02, -0.005, 0.0, 0.005])
    np.testing.assert_array_equal(stiffness_targets(s, 100.0, 0.0), [100, 100, 0, 0])
    np.testing.assert_array_equal(stiffness_targets(s, 100.0, -0.01), [100, 0, 0, 0])   # C < 0: inhibit more
    np.testing.assert_array_equal(stiffness_targets(s, 100.0, 0.01), [100, 100, 100, 100])  # C > 0: less


def test_ramp_reaches_k_after_t_k_not_before():
    ramp = StiffnessRamp(1, K, 1.0)
    dt = 0.01
    values = [ramp.step([K], dt)[0] for _ in range(100)]
    assert values[49] == pytest.approx(K / 2)
    assert values[98] < K                      # 0.99 s: not yet
    assert values[99] == pytest.approx(K)      # 1.00 s: there
    assert ramp.step([K], dt)[0] == pytest.approx(K)  # and stays
    down = [ramp.step([0.0], dt)[0] for _ in range(100)]
    assert down[98] > 0 and down[99] == pytest.approx(0.0, abs=1e-9)


def test_ramp_zero_time_jumps_and_zero_dt_holds():
    ramp = StiffnessRamp(2, 50.0, 0.0)
    np.testing.assert_array_equal(ramp.step([50.0, 0.0], 0.01), [50.0, 0.0])
    ramp = StiffnessRamp(1, 50.0, 1.0)
    assert ramp.step([50.0], 0.0)[0] == 0.0


def test_controller_jaic_msc_maic_modes(elbow):
    description, polynomial = elbow
    theta, target = np.array([0.0]), np.array([-np.pi / 6])
    jac = polynomial.jacobian(theta)
    lengths = polynomial.lengths(theta)
    target_lengths = polynomial.lengths(target)
    jaic = AntagonistInhibition(3, 'jaic', K, 0.0, 1.0, 1e-3)
    K_out, s = jaic.update(0.5, jac, theta, target, lengths, target_lengths)
    np.testing.assert_allclose(K_out, [0.0, K / 2, K / 2])
    msc = AntagonistInhibition(3, 'msc', K, 0.0, 1.0, 1e-3)
    K_out, s_msc = msc.update(1.0, jac, theta, target, lengths, target_lengths)
    np.testing.assert_allclose(K_out, [K, K, K])
    np.testing.assert_allclose(s_msc, s)  # reported with the joint formula
    maic = AntagonistInhibition(3, 'maic', K, 0.0, 0.0, 1e-3)
    K_out, s_m = maic.update(0.01, jac, theta, target, lengths, target_lengths)
    np.testing.assert_allclose(s_m, target_lengths - lengths)
    np.testing.assert_array_equal(K_out, [0.0, K, K])  # triceps lengthens, flexors shorten
    assert np.all(jaic.no_target()[0] == 0) and np.all(jaic.no_target()[1] == 0)


def test_overshoot_reverses_signs(elbow):
    description, polynomial = elbow
    theta, target = np.array([-1.7]), np.array([-np.pi / 2])  # past the target: must extend back
    s = joint_antagonist_value(polynomial.jacobian(theta), theta, target, 1e-3, np.zeros(3))
    assert s[0] < 0 and s[1] > 0 and s[2] > 0


def test_bad_mode():
    with pytest.raises(ValueError):
        AntagonistInhibition(3, 'xyz')


def test_grouped_direction_keeps_a_still_group_out_of_a_moving_one():
    """On the body JAIC takes the direction per muscle group: the right leg, 0.5 mrad from its target (inside
    the deadband), keeps its previous s while the right elbow flexes; taken over all joints at once the
    elbow's move would have given the leg an s of 0 (its joints' share of the direction)."""
    body = load_description('body')
    polynomial = MusclePolynomialModel.fit(body, degree=2, samples=300)
    index, muscles = body.joint_index(), body.muscle_index()
    theta = body.calibration_vector()
    target = theta.copy()
    target[index['right_elbow_pitch']] -= 0.5
    target[index['right_knee_flexion']] += 5e-4
    previous = np.full(116, 0.123)
    jacobian = polynomial.jacobian(theta)
    inhibition = AntagonistInhibition(116, 'jaic', K, 0.0, 1.0, deadband=0.01, groups=body.muscle_groups())
    inhibition._joint_s = previous.copy()
    _, s = inhibition.update(0.002, jacobian, theta, target, None, None)
    assert s[muscles['right_vastus_lateralis']] == 0.123                 # leg: kept
    assert s[muscles['right_brachialis']] < -0.01                          # arm: flexor, agonist
    assert s[muscles['right_triceps_brachii']] > 0.01
    whole = joint_antagonist_value(jacobian, theta, target, 0.01, previous)
    assert abs(whole[muscles['right_vastus_lateralis']]) < 1e-3
