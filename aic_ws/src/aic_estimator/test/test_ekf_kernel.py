"""The compiled grouped EKF step (ekf_kernel, GroupedJointAngleEKF(compiled=True)) against the numpy/filterpy
reference (compiled=False: one JointAngleEKF per group) on the elbow, the arm and the body, with random
polynomial models of their muscle structure and measurements along a random smooth trajectory."""

import importlib.util
from pathlib import Path

import numpy as np
import pytest

from aic_estimator.ekf import GroupedJointAngleEKF

_spec = importlib.util.spec_from_file_location(
    'polynomial_kernel_tests',
    Path(__file__).resolve().parents[2] / 'kengoro_description' / 'test' / 'test_polynomial_kernel.py')
_tests = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(_tests)
random_model = _tests.random_model

DT_NS = 2_000_000


def measurements(polynomial, d, steps, seed=0):
    """(stamps, lengths, velocities) of a smooth random trajectory inside the joint range, with noise."""
    rng = np.random.default_rng(seed)
    centre, half = (d.joint_upper + d.joint_lower) / 2, (d.joint_upper - d.joint_lower) / 2
    phase, rate = rng.uniform(0, 2 * np.pi, len(centre)), rng.uniform(0.5, 2.0, len(centre))
    for k in range(steps):
        t = k * DT_NS * 1e-9
        q = centre + 0.7 * half * np.sin(rate * t + phase)
        q_dot = 0.7 * half * rate * np.cos(rate * t + phase)
        lengths = polynomial.lengths(q) + rng.normal(0.0, 2e-4, len(d.muscles))
        velocities = polynomial.jacobian_reference(q) @ q_dot + rng.normal(0.0, 1e-2, len(d.muscles))
        yield (k + 1) * DT_NS, lengths, velocities


@pytest.mark.parametrize('model,steps', [('elbow', 2000), ('arm', 400), ('body', 150)])
def test_compiled_step_matches_the_reference(model, steps, tolerance=1e-11):
    """The compiled filter follows the reference: their sums differ by rounding (in the kernel's order, and
    in the order OpenBLAS picks for the CPU: the elbow's was bit for bit on AVX2 machines and 1.3e-15 rad off
    on an AVX-512 one), which the filter does not amplify (tolerance in rad and rad/s) over the run."""
    polynomial, d = random_model(model, 4)
    filters = [GroupedJointAngleEKF(polynomial, d.joint_lower, d.joint_upper, d.calibration_vector(),
                                    d.muscle_groups(), compiled=compiled, initial_angle_std=0.05,
                                    initial_velocity_std=0.1) for compiled in (True, False)]
    worst = 0.0
    for stamp, lengths, velocities in measurements(polynomial, d, steps):
        (angles, rates), (ref_angles, ref_rates) = (f.step(stamp, lengths, velocities) for f in filters)
        worst = max(worst, np.max(np.abs(angles - ref_angles)), np.max(np.abs(rates - ref_rates)))
    assert worst <= tolerance
    assert filters[0].last_time_ns == filters[1].last_time_ns == steps * DT_NS


def test_compiled_step_is_repeatable_and_checks_its_input():
    polynomial, d = random_model('arm', 3, seed=4)
    runs = []
    for _ in range(2):
        ekf = GroupedJointAngleEKF(polynomial, d.joint_lower, d.joint_upper, d.calibration_vector(),
                                   d.muscle_groups())
        runs.append(np.array([np.concatenate(ekf.step(s, length, v))
                              for s, length, v in measurements(polynomial, d, 50)]))
    np.testing.assert_array_equal(runs[0], runs[1])
    with pytest.raises(ValueError):
        ekf.step(50 * DT_NS, np.zeros(len(d.muscles)), np.zeros(len(d.muscles)))   # not after the last stamp
    with pytest.raises(ValueError):
        ekf.step(60 * DT_NS, np.full(len(d.muscles), np.nan), np.zeros(len(d.muscles)))


def test_read_only_measurements_run_the_kernel_the_set_up_compiled():
    """A node's measurements are read-only views into the received bytes; they must give the same estimate
    and run the kernel compiled for writable arrays (scripts/warm_kernels.py compiles that one), not a
    second one compiled on the robot's first ticks."""
    from aic_estimator import ekf_kernel
    polynomial, d = random_model('arm', 3, seed=5)
    filters = [GroupedJointAngleEKF(polynomial, d.joint_lower, d.joint_upper, d.calibration_vector(),
                                    d.muscle_groups()) for _ in range(2)]
    writable_count = None
    for stamp, lengths, velocities in measurements(polynomial, d, 20):
        expected = np.concatenate(filters[0].step(stamp, lengths, velocities))
        if writable_count is None:
            writable_count = len(ekf_kernel.step.signatures)
        lengths.setflags(write=False)
        velocities.setflags(write=False)
        np.testing.assert_array_equal(np.concatenate(filters[1].step(stamp, lengths, velocities)), expected)
    assert len(ekf_kernel.step.signatures) == writable_count
