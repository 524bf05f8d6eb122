"""Compile the numba kernels of the built workspace into their on-disk cache (numba's __pycache__ beside
each installed module), so that the first node started after a build does not spend its first ticks
compiling (measured 2026-12-17: up to 80 s for the EKF's kernels on a loaded 2-core machine, about 1 s to
load them from the cache). Run by scripts/setup_env.sh after each colcon build; one small model reaches
every kernel, whose types do not depend on the model's size."""

import numpy as np

from aic_estimator.ekf import GroupedJointAngleEKF
from kengoro_description import GeometricModel, load_description
from kengoro_description.muscle_polynomial import load_or_fit
from kengoro_sim.simulation import MuscleRobotSim


def main() -> None:
    description = load_description('elbow')
    polynomial = load_or_fit(description, '')
    posture = description.calibration_vector()
    polynomial.evaluate(posture)
    polynomial.jacobian(posture)
    ekf = GroupedJointAngleEKF(polynomial, description.joint_lower, description.joint_upper, posture,
                               description.muscle_groups())
    lengths = GeometricModel(description).muscle_lengths(posture)
    for tick in range(3):
        ekf.step(tick * 2_000_000, lengths, np.zeros_like(lengths))
    sim = MuscleRobotSim(description, timestep=0.0005)
    sim.step(None, 0.002)
    sim.step(np.zeros(len(description.muscle_names)), 0.002)


if __name__ == '__main__':
    main()
