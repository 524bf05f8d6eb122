"""jaic_ff's feed-forward of the holding torque (load_sharing.holding_feed_forward and shared_target_lengths with
``feed_forward``): hand calculations, and the statics of the actual robot by MuJoCo (its tendon Jacobian and
qfrc_bias) where the actual robot is the geometric model (model_error_scale 0)."""

import mujoco
import numpy as np

from aic_controller.load_sharing import holding_feed_forward, module_capacity, shared_target_lengths
from kengoro_description import GeometricModel, build_mjcf, load_description

K = 9806.65          # N/m: the paper's k = 10 kgf/cm
BIAS = 19.6133       # N: T_bias, 2 kgf
LIMIT = 490.3        # N: the driver's 50 kgf


def test_the_feed_forward_is_the_holding_torque_less_what_t_bias_gives():
    """One joint; a flexor (G = -20 mm/rad: it shortens as the joint goes positive, so it pulls it that way)
    and an extensor (+30 mm/rad), both at T_bias: they give -G^T T_bias = (0.02 - 0.03) 19.6133 = -0.196 N m.
    Holding 1.5 N m then needs 1.5 + 0.196 = 1.696 N m more."""
    feed_forward = holding_feed_forward(np.array([[-0.02], [0.03]]), [1.5], BIAS)
    np.testing.assert_allclose(feed_forward, [1.5 + 0.01 * BIAS])


def test_the_agonists_give_the_feed_forward_shared_by_moment_arm():
    """No stretch (the joint at its target): the stiffness law alone gives T_bias; with 1.3 N m fed forward
    two flexors of 20 and 30 mm/rad (equal modules) give x_i proportional to their arms, 0.02 x1 + 0.03 x2 =
    1.3: x = (20, 30) N. The inhibited extensor keeps its target. The MSC's law at these lengths,
    T_bias + K (l - l_target'), then pulls T_bias + x."""
    jacobian = np.array([[-0.02], [-0.03], [0.04]])
    lengths = np.array([0.30, 0.25, 0.20])
    targets = lengths.copy()                         # at the target: no stretch
    stiffness = np.array([K, K, 0.0])
    shared = shared_target_lengths(jacobian, stiffness, lengths, targets, [LIMIT] * 3, BIAS, K,
                                   feed_forward=[1.3])
    np.testing.assert_allclose(stiffness[:2] * (lengths[:2] - shared[:2]), [20.0, 30.0])
    assert shared[2] == targets[2]
    # Without a feed-forward the same call is jaic_ls's, which leaves a load-free group alone.
    np.testing.assert_array_equal(shared_target_lengths(jacobian, stiffness, lengths, targets, [LIMIT] * 3,
                                                        BIAS, K), targets)


def test_a_single_agonist_carries_the_feed_forward_and_the_limit_is_kept():
    """One flexor of 10 mm/rad: 1.0 N m is 100 N above T_bias. 10 N m would be 1000 N, above what its module
    gives (50 kgf less T_bias, 470.7 N): no x within the bounds, so the plain law's target stays."""
    jacobian = np.array([[-0.01], [0.02]])
    lengths, targets, stiffness = np.array([0.3, 0.2]), np.array([0.3, 0.2]), np.array([K, 0.0])
    shared = shared_target_lengths(jacobian, stiffness, lengths, targets, [LIMIT] * 2, BIAS, K, feed_forward=[1.0])
    np.testing.assert_allclose(K * (lengths[0] - shared[0]), 100.0)
    shared = shared_target_lengths(jacobian, stiffness, lengths, targets, [LIMIT] * 2, BIAS, K, feed_forward=[10.0])
    np.testing.assert_array_equal(shared, targets)


def test_a_derated_module_gives_less_of_the_feed_forward():
    """Two equal flexors, one at 75 degC (derated to 26.6 kgf): the hot one takes less, by its
    capacity squared, and neither exceeds what its module can give."""
    module = load_description('elbow').module
    capacity = module_capacity([25.0, 75.0, 25.0], module)
    assert capacity[1] < capacity[0]
    jacobian = np.array([[-0.03], [-0.03], [0.03]])
    lengths = targets = np.array([0.3, 0.3, 0.3])
    stiffness = np.array([K, K, 0.0])
    shared = shared_target_lengths(jacobian, stiffness, lengths, targets, capacity, BIAS, K, feed_forward=[3.0])
    pull = K * (lengths[:2] - shared[:2])
    weights = capacity[:2] - BIAS
    np.testing.assert_allclose(pull, 3.0 / 0.03 * weights ** 2 / np.sum(weights ** 2))
    assert np.all(pull <= weights)


def test_with_an_exact_model_the_target_is_the_actual_robots_equilibrium():
    """The actual robot equal to the geometric model (model_error_scale 0), the elbow at -120 deg with the
    flexors the agonists (the triceps inhibited) and no stretch: T_bias on every wire plus the shared
    feed-forward on the flexors makes the wires' torque -sum T dl/dtheta equal to what holds the forearm,
    both by MuJoCo (its tendon Jacobian and qfrc_bias at rest), not the geometric model the controller used."""
    description = load_description('elbow')
    geometric = GeometricModel(description)
    theta = np.radians([-120.0])
    jacobian = geometric.muscle_jacobian(theta)
    lengths = geometric.muscle_lengths(theta)
    names = description.muscle_names
    stiffness = np.array([0.0 if name == 'triceps_brachii' else K for name in names])
    feed_forward = holding_feed_forward(jacobian, geometric.holding_torque(theta), BIAS)
    shared = shared_target_lengths(jacobian, stiffness, lengths, lengths, [LIMIT] * len(names), BIAS, K,
                                   feed_forward=feed_forward)
    tensions = BIAS + stiffness * (lengths - shared)

    model = mujoco.MjModel.from_xml_string(build_mjcf(description, 'actual', 0.0))
    data = mujoco.MjData(model)
    data.qpos[model.joint('elbow_pitch').qposadr[0]] = theta[0]
    mujoco.mj_forward(model, data)
    dense = np.zeros((model.ntendon, model.nv))
    mujoco.mju_sparse2dense(dense, data.ten_J, model.ten_J_rownnz, model.ten_J_rowadr, model.ten_J_colind)
    dof = model.joint('elbow_pitch').dofadr[0]
    arms = np.array([dense[model.tendon(name).id, dof] for name in names])
    wires_torque = -tensions @ arms
    assert abs(wires_torque - data.qfrc_bias[dof]) < 0.01 * abs(data.qfrc_bias[dof])
    # The plain law there gives only the wires' T_bias: far from holding the forearm.
    assert abs(-BIAS * np.sum(arms) - data.qfrc_bias[dof]) > 0.5
