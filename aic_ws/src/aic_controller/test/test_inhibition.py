"""The antagonist inhibition formulas with numbers."""

import numpy as np
import pytest

from aic_controller.inhibition import (
    AntagonistInhibition,
    StiffnessRamp,
    TargetRate,
    intended_direction,
    joint_antagonist_value,
    muscle_antagonist_value,
    stiffness_targets,
)
from kengoro_description import GeometricModel, MusclePolynomialModel, load_description

K = 9806.65


@pytest.fixture(scope='module')
def elbow():
    description = load_description('elbow')
    return description, MusclePolynomialModel.fit(description)


def test_jaic_sign_for_flexion_target(elbow):
    description, polynomial = elbow
    names = description.muscle_names
    theta, target = np.array([0.0]), np.array([-np.pi / 6])  # flex by 30 deg from straight
    s = joint_antagonist_value(polynomial.jacobian(theta), target - theta, np.zeros(3))
    assert s[names.index('brachialis')] < -0.01      # agonist: shortens while flexing
    assert s[names.index('biceps_brachii')] < -0.01  # agonist
    assert s[names.index('triceps_brachii')] > 0.03  # antagonist: lengthens
    # normalised: s is G itself times the unit direction -1
    np.testing.assert_allclose(s, -polynomial.jacobian(theta)[:, 0])
    k = stiffness_targets(s, K, 0.0)
    assert k[names.index('triceps_brachii')] == 0.0 and k[names.index('brachialis')] == K


def test_jaic_formula_two_joints():
    jacobian = np.array([[0.02, -0.01], [-0.03, 0.04]])
    s = joint_antagonist_value(jacobian, [0.3, 0.4], np.zeros(2))
    np.testing.assert_allclose(s, [0.02 * 0.6 - 0.01 * 0.8, -0.03 * 0.6 + 0.04 * 0.8])


def test_paper_rule_decides_on_any_nonzero_error_and_keeps_only_at_zero():
    """The paper's rule: the direction comes from theta_target - theta however small; 0/0 keeps s."""
    jacobian = np.array([[0.02], [-0.03]])
    previous = np.array([-0.5, 0.5])
    np.testing.assert_allclose(joint_antagonist_value(jacobian, [1e-9], previous), [0.02, -0.03])
    np.testing.assert_allclose(joint_antagonist_value(jacobian, [-1e-9], previous), [-0.02, 0.03])
    np.testing.assert_array_equal(joint_antagonist_value(jacobian, [0.0], previous), previous)


def run_elbow(inhibition, polynomial, estimates, targets):
    """s of every tick (n, 3) for estimates and targets (rad) of the elbow."""
    rows = []
    for theta, target in zip(estimates, targets):
        theta, target = np.array([theta]), np.array([target])
        rows.append(inhibition.update(0.002, polynomial.jacobian(theta), theta, target, None, None)[1])
    return np.array(rows)


def test_extension_flips_the_roles(elbow):
    """Flex from 0 to -90 deg, then extend back to -30 (the estimate 1 deg behind the moving target):
    the flexors are agonists of the flexion and antagonists of the extension, the triceps the reverse,
    in both joint modes."""
    description, polynomial = elbow
    names = description.muscle_names
    flex = np.radians(np.linspace(0, -90, 50))
    extend = np.radians(np.linspace(-90, -30, 50))
    lag = np.radians(1.0)
    targets = np.concatenate([flex, extend])
    estimates = np.concatenate([flex + lag, extend - lag])
    for mode in ('jaic', 'jaic_intent'):
        s = run_elbow(AntagonistInhibition(3, mode, K, 0.0, 1.0), polynomial, estimates, targets)
        flexors = [names.index('brachialis'), names.index('biceps_brachii')]
        triceps = names.index('triceps_brachii')
        assert np.all(s[1:50, flexors] < 0) and np.all(s[1:50, triceps] > 0), mode
        assert np.all(s[51:, flexors] > 0) and np.all(s[51:, triceps] < 0), mode


def test_intent_band_from_the_length_uncertainty(elbow):
    """jaic_intent: an error whose length change |G e| is within the length uncertainty (1 mm) gives the
    direction of the target's last change; a larger one is the paper's rule, reversal included."""
    description, polynomial = elbow
    theta = np.array([-np.pi / 2])
    jacobian = polynomial.jacobian(theta)
    largest_arm = np.max(np.abs(jacobian))       # m/rad: the band in angle is 1 mm / largest moment arm
    band = 1e-3 / largest_arm
    assert 0.5 < np.degrees(band) < 2.0          # about a degree at the elbow
    flexing = np.array([-0.01])                  # the target's last change: flexion
    inside, outside = np.array([0.9 * band]), np.array([1.1 * band])  # errors towards extension
    np.testing.assert_array_equal(intended_direction(jacobian, inside, flexing, 1e-3), flexing)
    np.testing.assert_array_equal(intended_direction(jacobian, outside, flexing, 1e-3), outside)
    # A rest after a flexion: the estimate wanders inside the band around the target; roles stay put.
    inhibition = AntagonistInhibition(3, 'jaic_intent', K, 0.0, 1.0)
    target = -np.pi / 2
    targets = [target + 0.01, target] + [target] * 40
    estimates = [target + 0.02, target + 0.01] + list(target + 0.8 * band * np.sin(np.arange(40)))
    s = run_elbow(inhibition, polynomial, estimates, targets)
    brachialis = description.muscle_names.index('brachialis')
    assert s[0, brachialis] == 0.0 and np.all(s[1:, brachialis] < 0)   # tick 0: no change yet, inside: 0/0
    # The literal rule on the same rest flips with every sign of the error.
    s_paper = run_elbow(AntagonistInhibition(3, 'jaic', K, 0.0, 1.0), polynomial, estimates, targets)
    assert np.sum(np.diff(np.sign(s_paper[2:, brachialis])) != 0) > 10
    # An overshoot beyond the band reverses the roles as in the paper.
    s = run_elbow(inhibition, polynomial, [target - 1.5 * band], [target])
    assert s[0, brachialis] > 0


def test_jaic_ff_decides_with_the_intended_direction(elbow):
    """jaic_ff's roles are jaic_intent's: on the rest above (the estimate inside the band around the target
    after a flexion) the brachialis stays the agonist on every tick, where the paper's rule flips it."""
    description, polynomial = elbow
    band = 1e-3 / np.max(np.abs(polynomial.jacobian(np.array([-np.pi / 2]))))
    target = -np.pi / 2
    targets = [target + 0.01, target] + [target] * 40
    estimates = [target + 0.02, target + 0.01] + list(target + 0.8 * band * np.sin(np.arange(40)))
    s = run_elbow(AntagonistInhibition(3, 'jaic_ff', K, 0.0, 1.0), polynomial, estimates, targets)
    assert np.all(s[1:, description.muscle_names.index('brachialis')] < 0)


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
    jaic = AntagonistInhibition(3, 'jaic', K, 0.0, 1.0)
    K_out, s = jaic.update(0.5, jac, theta, target, lengths, target_lengths)
    np.testing.assert_allclose(K_out, [0.0, K / 2, K / 2])
    msc = AntagonistInhibition(3, 'msc', K, 0.0, 1.0)
    K_out, s_msc = msc.update(1.0, jac, theta, target, lengths, target_lengths)
    np.testing.assert_allclose(K_out, [K, K, K])
    np.testing.assert_allclose(s_msc, s)  # reported with the joint formula
    maic = AntagonistInhibition(3, 'maic', K, 0.0, 0.0)
    K_out, s_m = maic.update(0.01, jac, theta, target, lengths, target_lengths)
    np.testing.assert_allclose(s_m, target_lengths - lengths)
    np.testing.assert_array_equal(K_out, [0.0, K, K])  # triceps lengthens, flexors shorten
    assert np.all(jaic.no_target()[0] == 0) and np.all(jaic.no_target()[1] == 0)


def test_overshoot_reverses_signs(elbow):
    description, polynomial = elbow
    theta, target = np.array([-1.7]), np.array([-np.pi / 2])  # past the target: must extend back
    s = joint_antagonist_value(polynomial.jacobian(theta), target - theta, np.zeros(3))
    assert s[0] < 0 and s[1] > 0 and s[2] > 0


def test_bad_mode():
    with pytest.raises(ValueError):
        AntagonistInhibition(3, 'xyz')


def test_grouped_direction_keeps_a_still_group_out_of_a_moving_one():
    """On the body JAIC takes the direction per muscle group. The right leg exactly at its target (0/0)
    keeps its previous s while the right elbow flexes; taken over all joints at once the elbow's move would
    have given the leg an s of 0 (its joints' share of the direction). With jaic_intent a leg 0.5 mrad off
    its target (inside the band, its target never changed) keeps its s too; the paper's rule decides it."""
    body = load_description('body')
    polynomial = MusclePolynomialModel.fit(body, degree=2, samples=300)
    index, muscles = body.joint_index(), body.muscle_index()
    theta = body.calibration_vector()
    target = theta.copy()
    target[index['right_elbow_pitch']] -= 0.5
    previous = np.full(116, 0.123)
    jacobian = polynomial.jacobian(theta)
    inhibition = AntagonistInhibition(116, 'jaic', K, 0.0, 1.0, groups=body.muscle_groups())
    inhibition._joint_s = previous.copy()
    _, s = inhibition.update(0.002, jacobian, theta, target, None, None)
    assert s[muscles['right_vastus_lateralis']] == 0.123                 # leg: kept
    assert s[muscles['right_brachialis']] < -0.01                          # arm: flexor, agonist
    assert s[muscles['right_triceps_brachii']] > 0.01
    whole = joint_antagonist_value(jacobian, target - theta, previous)
    assert abs(whole[muscles['right_vastus_lateralis']]) < 1e-3
    target[index['right_knee_flexion']] += 5e-4
    for mode, kept in (('jaic_intent', True), ('jaic', False)):
        inhibition = AntagonistInhibition(116, mode, K, 0.0, 1.0, groups=body.muscle_groups())
        inhibition._joint_s = previous.copy()
        _, s = inhibition.update(0.002, jacobian, theta, target, None, None)
        assert (s[muscles['right_vastus_lateralis']] == 0.123) == kept, mode


def test_jaic_load_without_gravity_is_the_paper_rule():
    rng = np.random.default_rng(7)
    jacobian = rng.normal(0.0, 0.03, (6, 3))
    for _ in range(20):
        theta, target = rng.normal(0.0, 0.5, 3), rng.normal(0.0, 0.5, 3)
        load = AntagonistInhibition(6, 'jaic_load', K, 0.0, 1.0)
        s = load.update(0.002, jacobian, theta, target, None, None, holding_torque=np.zeros(3))[1]
        error = target - theta
        np.testing.assert_allclose(s, jacobian @ error / np.linalg.norm(error), atol=1e-15)


def test_jaic_load_keeps_the_load_carriers_until_the_error_outweighs_the_load():
    """One joint, two flexors (lengthen as the joint extends, theta up) and a triceps, holding torque -2 N m
    (flexing) against gravity. Hand calculation: K_joint = k (0.03^2 + 0.02^2 + 0.025^2) = 18.88 N m/rad,
    so an extension error outweighs the load beyond 2 / 18.88 = 0.106 rad."""
    jacobian = np.array([[0.03], [0.02], [-0.025]])
    hold = np.array([-2.0])
    for error, agonists in ((0.09, [K, K, 0.0]), (0.12, [0.0, 0.0, K]), (-0.3, [K, K, 0.0])):
        inhibition = AntagonistInhibition(3, 'jaic_load', K, 0.0, 0.0)
        stiffness, s = inhibition.update(0.002, jacobian, np.zeros(1), np.array([error]), None, None, hold)
        np.testing.assert_array_equal(stiffness, agonists)
        np.testing.assert_allclose(np.abs(s), np.abs(jacobian[:, 0]))
    with pytest.raises(ValueError):
        AntagonistInhibition(3, 'jaic_load', K).update(0.002, jacobian, np.zeros(1), np.ones(1), None, None)


def test_a_slow_extension_with_gravity_keeps_the_flexors_as_agonists(elbow):
    """The elbow extending from -90 to -30 deg with the estimate 1 deg behind the target: the paper's rule
    makes the triceps the agonist and inhibits the flexors that hold the forearm up; jaic_load keeps the
    flexors, with the elbow model's own forearm weight (1.4-2.2 N m here; MSC's sag under it, where the
    error takes over, is 1.9-3.6 deg). 20 deg behind (a fast move), it is the paper's."""
    description, polynomial = elbow
    names = description.muscle_names
    flexors, triceps = [names.index('brachialis'), names.index('biceps_brachii')], names.index('triceps_brachii')
    model = GeometricModel(description)
    for lag_deg, flexors_agonist in ((1.0, True), (20.0, False)):
        for target_deg in (-80.0, -60.0, -40.0):
            theta, target = np.radians([target_deg - lag_deg]), np.radians([target_deg])
            hold = model.holding_torque(theta)
            assert hold[0] < -0.1                     # the forearm's weight extends the elbow
            paper = AntagonistInhibition(3, 'jaic', K, 0.0, 0.0).update(
                0.002, polynomial.jacobian(theta), theta, target, None, None)[0]
            load = AntagonistInhibition(3, 'jaic_load', K, 0.0, 0.0).update(
                0.002, polynomial.jacobian(theta), theta, target, None, None, hold)[0]
            assert paper[triceps] == K and np.all(paper[flexors] == 0.0)
            if flexors_agonist:
                assert load[triceps] == 0.0 and np.all(load[flexors] == K), target_deg
            else:
                np.testing.assert_array_equal(load, paper)


def test_target_rate_of_a_stream_a_step_and_a_stream_that_ended():
    """20 Hz targets 0.01 rad apart at 2 ms ticks: 0.2 rad/s from the second change on (the first change is
    divided by the time since the start); 0 once a target has stood longer than the stream's interval; a
    single step after a long stand is divided by that stand."""
    rate = TargetRate()
    ticks = [np.array([0.01 * (i // 25)]) for i in range(100)]   # a change every 25 ticks = 0.05 s
    rates = [rate.update(target, 0.002)[0] for target in ticks]
    assert rates[0] == 0.0 and rates[24] == 0.0
    assert rates[25] == pytest.approx(0.01 / 0.05)               # 25 ticks since the start
    assert rates[50] == pytest.approx(0.2) and rates[99] == pytest.approx(0.2)
    # The last change was at tick 75: ticks 76-99 and one more make 0.05 s, the stream's own interval.
    assert rate.update(ticks[-1], 0.002)[0] == pytest.approx(0.2)
    assert rate.update(ticks[-1], 0.002)[0] == 0.0               # 0.052 s > the 0.05 s interval
    for _ in range(499):                                         # a stand of 1 s in all, then a step
        rate.update(ticks[-1], 0.002)
    assert rate.update(np.array([0.5]), 0.002)[0] == pytest.approx((0.5 - 0.03) / (0.052 + 0.998 + 0.002))


def test_jaic_predict_decides_on_the_error_t_k_over_2_ahead():
    """One joint, a flexor (G = -0.02 m/rad: shortens as theta grows) and an extensor (+0.02), target 0,
    t_k = 1 s so t_p = 0.5 s. At theta = -0.1 rad moving at +0.3 rad/s the error +0.1 rad predicts
    0.1 - 0.5 * 0.3 = -0.05: already past the target, so the extensor brakes (s = +0.02 * -1 < 0) where the
    paper's rule still drives the flexor. Still, the two rules agree."""
    jacobian = np.array([[-0.02], [0.02]])
    theta, target = np.array([-0.1]), np.array([0.0])
    predict = AntagonistInhibition(2, 'jaic_predict', K, 0.0, 1.0)
    paper = AntagonistInhibition(2, 'jaic', K, 0.0, 1.0)
    assert predict.prediction_time == 0.5
    _, s = predict.update(0.002, jacobian, theta, target, None, None, velocity=np.array([0.3]))
    np.testing.assert_allclose(s, [0.02, -0.02])
    _, s_paper = paper.update(0.002, jacobian, theta, target, None, None, velocity=np.array([0.3]))
    np.testing.assert_allclose(s_paper, [-0.02, 0.02])
    _, s = predict.update(0.002, jacobian, theta, target, None, None, velocity=np.array([0.1]))
    np.testing.assert_allclose(s, [-0.02, 0.02])                 # 0.1 - 0.05 > 0: the flexor drives
    with pytest.raises(ValueError, match='velocities'):
        predict.update(0.002, jacobian, theta, target, None, None)


def test_jaic_predict_follows_a_moving_target_without_braking():
    """Tracking a target that moves at 0.2 rad/s with the estimate 0.02 rad behind it and the same speed:
    the predicted error is the error itself (the rates cancel), so the flexor keeps driving; the velocity
    alone, without the target's rate, would predict 0.02 - 0.5 * 0.2 < 0 and brake."""
    jacobian = np.array([[-0.02], [0.02]])
    predict = AntagonistInhibition(2, 'jaic_predict', K, 0.0, 1.0)
    for i in range(200):
        target = np.array([0.01 * (i // 25)])
        _, s = predict.update(0.002, jacobian, target - 0.02, target, None, None, velocity=np.array([0.2]))
    np.testing.assert_allclose(s, [-0.02, 0.02])
