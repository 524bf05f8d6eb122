"""jaic_ls's load sharing among the agonists, with numbers: hand calculations and a second solver (scipy's
SLSQP on the same quadratic programme)."""

import numpy as np
import pytest
from scipy.optimize import minimize

from aic_controller.load_sharing import module_capacity, share, shared_target_lengths
from kengoro_description import load_description

K = 9806.65          # N/m: the paper's k = 10 kgf/cm
BIAS = 19.6133       # N: T_bias, 2 kgf
LIMIT = 490.3        # N: the driver's 50 kgf
W = LIMIT - BIAS     # what a cool module gives above T_bias


def test_equal_muscles_share_equally():
    """Two flexors with the same moment arm and module; only one is stretched (3 cm): 294 N above T_bias
    become 147 N each, and the targets move so that the stiffness law gives them at these lengths."""
    jacobian = np.array([[0.03], [0.03], [-0.03]])           # flexor, flexor, extensor (m/rad)
    lengths = np.array([0.30, 0.30, 0.30])
    targets = np.array([0.27, 0.31, 0.20])                   # stretched 30 mm, short by 10 mm, extensor
    stiffness = np.array([K, K, 0.0])                        # the extensor inhibited
    shared = shared_target_lengths(jacobian, stiffness, lengths, targets, [LIMIT] * 3, BIAS, K)
    pull = stiffness[:2] * (lengths[:2] - shared[:2])
    np.testing.assert_allclose(pull, [0.5 * K * 0.03] * 2)
    assert shared[2] == targets[2]


def test_share_is_proportional_to_moment_arm_and_capacity_squared():
    """Unbounded, x_i = w_i^2 g_i tau / sum_j w_j^2 g_j^2 (one joint). Moment arms 20 and 40 mm, equal
    modules, 100 N above T_bias on the first: tau = 2 N m; x = [0.02, 0.04] * 2 / (0.02^2 + 0.04^2)."""
    x = share(np.array([[0.02], [0.04]]), [100.0, 0.0], [W, W])
    np.testing.assert_allclose(x, [20.0, 40.0])
    # A module that can give half as much takes a quarter of the equal module's share at the same arm.
    x = share(np.array([[0.03], [0.03]]), [100.0, 0.0], [W, W / 2])
    np.testing.assert_allclose(x, [80.0, 20.0])


def test_limits_respected_and_the_rest_carried_by_the_others():
    """Moment arms 30 and 10 mm, 12 N m asked: unbounded the first would take 360 / 0.01 ... by hand:
    x ~ [0.03, 0.01] * 12 / (0.03^2 + 0.01^2) = [360, 120] N, inside the limits; at 15 N m: [450, 150],
    450 < W = 470.7 still; at 16 N m [480, 160]: the first is held at W and the second carries the rest,
    (16 - 0.03 W) / 0.01."""
    G = np.array([[0.03], [0.01]])
    np.testing.assert_allclose(share(G, [12.0 / 0.03, 0.0], [W, W]), [360.0, 120.0])
    x = share(G, [16.0 / 0.03, 0.0], [W, W])                 # x0 = 533 N: above the limit itself
    np.testing.assert_allclose(x, [W, (16.0 - 0.03 * W) / 0.01])
    assert np.all(x <= W) and np.all(x >= 0.0)


def test_more_than_the_agonists_can_give_is_left_as_the_stiffness_law_asks():
    G = np.array([[0.03], [0.01]])
    x0 = np.array([W, W * 1.5])                              # tau above 0.04 W: no x within the limits
    np.testing.assert_array_equal(share(G, x0, [W, W]), x0)


def test_inhibited_muscles_untouched_and_a_single_agonist_unchanged():
    jacobian = np.array([[0.03], [0.02], [-0.03]])
    lengths = np.array([0.30, 0.30, 0.30])
    targets = np.array([0.27, 0.31, 0.25])                   # the extensor is stretched 5 cm
    # One agonist: nothing changes, bit for bit, whatever the inhibited muscles' stretch.
    single = shared_target_lengths(jacobian, np.array([K, 0.0, 0.0]), lengths, targets, [LIMIT] * 3, BIAS, K)
    np.testing.assert_array_equal(single, targets)
    # Two agonists share; the inhibited extensor keeps its target, so the stiffness law gives it T_bias.
    shared = shared_target_lengths(jacobian, np.array([K, K, 0.0]), lengths, targets, [LIMIT] * 3, BIAS, K)
    assert shared[2] == targets[2]
    assert not np.allclose(shared[:2], targets[:2])


def test_joint_torques_kept_and_the_same_optimum_as_a_second_solver():
    """Six agonists on three joints, one module derated: the torque of the stiffness law's tensions is
    kept and the tensions are those SLSQP finds for min sum (x/w)^2, G^T x = tau, 0 <= x <= w."""
    rng = np.random.default_rng(18)
    G = rng.uniform(-0.02, 0.04, size=(6, 3))
    x0 = np.array([300.0, 0.0, 50.0, 0.0, 120.0, 10.0])
    w = np.array([W, W, W, W / 3, W, W])
    x = share(G, x0, w)
    np.testing.assert_allclose(G.T @ x, G.T @ x0, atol=1e-6)
    reference = minimize(lambda v: np.sum((v / w) ** 2), x0, method='SLSQP', bounds=list(zip(0 * w, w)),
                         constraints={'type': 'eq', 'fun': lambda v: G.T @ v - G.T @ x0},
                         options={'ftol': 1e-12, 'maxiter': 500})
    assert reference.success
    np.testing.assert_allclose(x, reference.x, atol=1e-3)
    assert np.sum((x / w) ** 2) < np.sum((x0 / w) ** 2)


def test_module_capacity_follows_the_drivers_derating():
    """The elbow's module: 50 kgf up to 60 degC; at 75 degC the current limit is a quarter of the way from
    the safe-hold current to max_current, so the tension is tension_per_current times that; at 80 T_bias."""
    module = load_description('elbow').module
    per_amp = module.torque_constant * module.gear_ratio * module.gear_efficiency / module.pulley_radius
    hold = module.bias_tension / per_amp
    capacity = module_capacity([25.0, 59.9, 75.0, 80.0, 95.0], module)
    np.testing.assert_allclose(capacity[:2], module.tension_limit)
    assert capacity[2] == pytest.approx(per_amp * (hold + 0.25 * (module.max_current - hold)))
    np.testing.assert_allclose(capacity[3:], module.bias_tension)
