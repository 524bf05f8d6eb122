"""Compile the numba kernels of the built workspace into their on-disk cache (numba's __pycache__ beside
each installed module), so that the first node started after a build does not spend its first ticks
compiling (measured: up to 80 s for the EKF's kernels on a loaded 2-core machine, about 1 s to
load them from the cache). Run by scripts/setup_env.sh after each colcon build. The EKF's kernel is typed
by the number of muscle groups (a tuple of one entry per group), so each model with its own count is
warmed; the other kernels' types do not depend on the model, and every update-step kernel sees writable
arrays (the callers copy a message's read-only views), as here; the input checks' kernels see both a raw
message's read-only views and a typed message's arrays (``warm_checks``)."""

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


def warm_checks() -> None:
    """The compiled fast paths of the input checks (aic_common.checks.validation_kernel), for the arrays they get:
    a raw message's read-only, unaligned views and a typed message's (or a test's) own arrays."""
    from rclpy.serialization import serialize_message
    from sensor_msgs.msg import JointState

    from aic_common.checks.validation import (
        MuscleLimits,
        check_joint_states,
        check_muscle_command,
        check_muscle_states,
        check_muscle_stiffness,
        check_muscle_tensions,
    )
    from aic_common.wire.cdr_codec import MESSAGE_TYPES, CdrDecoder
    from aic_interfaces.msg import MuscleCommand, MuscleState, MuscleStiffness, MuscleTension
    description = load_description('elbow')
    muscles, joints = description.muscle_names, description.joint_names
    n = len(muscles)
    lengths = list(GeometricModel(description).muscle_lengths(description.calibration_vector()))
    limits = MuscleLimits.from_module(description.module)
    typed = {
        MuscleState: MuscleState(name=muscles, length=lengths, velocity=[0.0] * n, tension=[20.0] * n,
                                 temperature=[25.0] * n, current=[0.0] * n, status=[0] * n),
        MuscleStiffness: MuscleStiffness(name=muscles, stiffness=[1.0] * n, target_length=lengths, s=[0.0] * n),
        MuscleTension: MuscleTension(name=muscles, tension=[20.0] * n),
        MuscleCommand: MuscleCommand(name=muscles, current=[0.0] * n),
        JointState: JointState(name=joints, position=list(description.calibration_vector()),
                               velocity=[0.0] * len(joints)),
    }
    checks = {
        MuscleState: lambda msg: check_muscle_states(msg, muscles, limits),
        MuscleStiffness: lambda msg: check_muscle_stiffness(msg, muscles),
        MuscleTension: lambda msg: check_muscle_tensions(msg, muscles, limits.load_cell_limit),
        MuscleCommand: lambda msg: check_muscle_command(msg, muscles, limits.max_current),
        JointState: lambda msg: check_joint_states(msg, joints, ('position', 'velocity'), description.joint_lower,
                                                   description.joint_upper),
    }
    for msg_type, msg in typed.items():
        names = joints if msg_type is JointState else muscles
        fields = ('position', 'velocity') if msg_type is JointState else None
        type_name = f'{msg_type.__module__.split(".")[0]}/msg/{msg_type.__name__}'
        decoded = CdrDecoder(MESSAGE_TYPES[type_name], names, fields).decode(serialize_message(msg))
        for message in (msg, decoded):
            error = checks[msg_type](message)
            assert error is None, f'{type_name}: {error}'


def main() -> None:
    warmed_group_counts = set()
    for model in MODELS:
        groups = len(load_description(model).muscle_groups())
        if groups not in warmed_group_counts:
            warm_estimator(model)
            warmed_group_counts.add(groups)
    warm_checks()
    description = load_description('elbow')
    sim = MuscleRobotSim(description, timestep=0.0005)
    sim.step(None, 0.002)
    sim.step(np.zeros(len(description.muscle_names)), 0.002)


if __name__ == '__main__':
    main()
