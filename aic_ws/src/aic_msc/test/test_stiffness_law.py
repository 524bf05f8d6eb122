import numpy as np

from aic_common.constants import KGF
from aic_msc.stiffness_law import bias_tensions, target_tensions
from kengoro_description import available_models, load_description


def test_shorter_than_target_keeps_exactly_bias():
    t = target_tensions(length=[0.10, 0.20], target_length=[0.12, 0.25], stiffness=[1000.0, 5000.0],
                        bias_tension=19.6133, max_tension=490.3)
    np.testing.assert_array_equal(t, [19.6133, 19.6133])


def test_longer_than_target_adds_stiffness_times_stretch():
    t = target_tensions(length=[0.13, 0.20], target_length=[0.12, 0.19], stiffness=[1000.0, 2500.0],
                        bias_tension=20.0, max_tension=490.3)
    np.testing.assert_allclose(t, [20.0 + 1000.0 * 0.01, 20.0 + 2500.0 * 0.01])


def test_inhibited_muscle_keeps_bias_whatever_its_length():
    t = target_tensions(length=[0.30], target_length=[0.10], stiffness=[0.0], bias_tension=20.0, max_tension=490.3)
    np.testing.assert_array_equal(t, [20.0])


def test_limit_applies():
    t = target_tensions(length=[0.20, 0.20], target_length=[0.10, 0.1999], stiffness=[1e4, 1e4],
                        bias_tension=20.0, max_tension=490.3)
    np.testing.assert_allclose(t, [490.3, 21.0])


def test_every_robot_keeps_2_kgf_and_limits_at_50_kgf():
    # The description's module is the one source of T_bias and of the driver's limiter (Kengoro's values).
    for model in available_models():
        module = load_description(model).module
        assert abs(module.bias_tension - 2 * KGF) < 1e-4 and abs(module.tension_limit - 50 * KGF) < 0.05
        np.testing.assert_array_equal(bias_tensions(3, module.bias_tension, module.tension_limit),
                                      [module.bias_tension] * 3)
        assert target_tensions([1.0], [0.0], [1e6], module.bias_tension, module.tension_limit)[0] == \
            module.tension_limit


def test_velocity_term_by_hand():
    """K (l - l_target + damping_time dl/dt): lengthening adds tension, shortening takes it away down to
    T_bias, an inhibited muscle holds T_bias at any speed, and without a velocity it is the paper's law."""
    length, target, stiffness = [0.11, 0.11, 0.11], [0.10, 0.10, 0.10], [1000.0, 1000.0, 0.0]
    velocity = [0.1, -0.4, 0.5]   # m/s
    t = target_tensions(length, target, stiffness, 20.0, 490.3, velocity=velocity, damping_time=0.05)
    # 1000 (0.01 + 0.005) = 15 N; 1000 (0.01 - 0.02) < 0 -> bias; K = 0 -> bias.
    np.testing.assert_allclose(t, [35.0, 20.0, 20.0])
    np.testing.assert_allclose(target_tensions(length, target, stiffness, 20.0, 490.3),
                               [30.0, 30.0, 20.0])
