"""Joint space control: PD torque and the tension distribution with numbers."""

import numpy as np
import pytest

from aic_controller.joint_space import JointSpaceController, joint_torque_from_tensions, pd_torque, tensions_for_torque
from kengoro_description import MusclePolynomialModel, load_description

BIAS, LIMIT = 19.6133, 490.3


def test_pd_torque():
    np.testing.assert_allclose(pd_torque([-1.0], [-0.5], [2.0], 20.0, 1.5), [20 * -0.5 - 1.5 * 2.0])


@pytest.mark.parametrize('torque', [-3.0, -0.5, 0.0, 0.7, 4.0])
def test_tensions_make_the_commanded_torque_elbow(torque):
    polynomial = MusclePolynomialModel.fit(load_description('elbow'))
    jac = polynomial.jacobian(np.array([-1.0]))
    tensions = tensions_for_torque(jac, [torque], BIAS, LIMIT)
    assert np.all(tensions >= BIAS - 1e-12) and np.all(tensions <= LIMIT)
    np.testing.assert_allclose(joint_torque_from_tensions(jac, tensions), [torque], atol=1e-3)
    # pulling flexors (G > 0 at -1 rad) gives negative (flexing) torque: only they rise above the bias
    if torque < -0.5:
        assert tensions[0] == pytest.approx(BIAS, abs=1e-6) and tensions[1] > BIAS + 1
    if torque > 0.5:
        assert tensions[0] > BIAS + 1 and tensions[1] == pytest.approx(BIAS, abs=1e-6)


def test_two_joint_redundant_case():
    jac = np.array([[0.02, 0.0], [-0.03, 0.0], [0.01, 0.02], [0.0, -0.025]])
    torque = np.array([1.2, -0.8])
    tensions = tensions_for_torque(jac, torque, BIAS, LIMIT)
    assert np.all(tensions >= BIAS)
    np.testing.assert_allclose(joint_torque_from_tensions(jac, tensions), torque, atol=1e-3)


def test_limit_clips():
    jac = np.array([[0.02], [-0.02]])
    tensions = tensions_for_torque(jac, [100.0], BIAS, LIMIT)  # needs 5000 N: clipped
    assert tensions[1] == LIMIT and tensions[0] == pytest.approx(BIAS)


def test_controller_and_idle():
    jsc = JointSpaceController(20.0, 1.0, BIAS, LIMIT)
    jac = np.array([[-0.03], [0.02], [0.03]])
    tensions = jsc.tensions(jac, [-1.0], [-0.9], [0.0])  # wants -2 N m (flexion)
    np.testing.assert_allclose(joint_torque_from_tensions(jac, tensions), [-2.0], atol=1e-3)
    np.testing.assert_array_equal(jsc.idle(3), [BIAS] * 3)
    with pytest.raises(ValueError):
        JointSpaceController(1.0, 1.0, 100.0, 50.0)
