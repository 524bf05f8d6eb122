"""Compile the numba kernels of the built workspace into their on-disk cache (numba's __pycache__ beside
each installed module), so that the first node started after a build does not spend its first ticks
compiling (measured 2026-12-17: up to 80 s for the EKF's kernels on a loaded 2-core machine, about 1 s to
load them from the cache). Run by scripts/setup_env.sh after each colcon build. The EKF's kernel is typed
by the number of muscle groups (a tuple of one entry per group), so each model with its own count is
warmed; the other kernels' types do not depend on the model, and every kernel sees writable arrays (the
callers copy a message's read-only views), as here."""

from pathlib import Path

import numpy as np

from aic_estimator.ekf import GroupedJointAngleEKF
from kengoro_description import GeometricModel, load_description
from kengoro_description.muscle_polynomial import load_or_fit
from kengoro_sim.simulation import MuscleRobotSim

MODELS = ('elbow', 'arm', 'body')
"""The models the graph runs (launch_graph.sh --model); one per count of muscle groups is warmed."""
POLYNOMIALS = Path(__file__).resolve().parents[1] / 'config' / 'muscle_polynomials'


def warm_estimator(model: str) -> None:
    description = load_description(model)
    polynomial_file = POLYNOMIALS / f'{model}.yaml'
    polynomial = load_or_fit(description, str(polynomial_file) if polynomial_file.exists() else '')
    posture = description.calibration_vector()
    polynomial.evaluate(posture)
    polynomial.jacobian(posture)
    ekf = GroupedJointAngleEKF(polynomial, description.joint_lower, description.joint_upper, posture,
                               description.muscle_groups())
    lengths = GeometricModel(description).muscle_lengths(posture)
    for tick in range(3):
        ekf.step(tick * 2_000_000, lengths, np.zeros_like(lengths))


def main() -> None:
    warmed_group_counts = set()
    for model in MODELS:
        groups = len(load_description(model).muscle_groups())
        if groups not in warmed_group_counts:
            warm_estimator(model)
            warmed_group_counts.add(groups)
    description = load_description('elbow')
    sim = MuscleRobotSim(description, timestep=0.0005)
    sim.step(None, 0.002)
    sim.step(np.zeros(len(description.muscle_names)), 0.002)


if __name__ == '__main__':
    main()
