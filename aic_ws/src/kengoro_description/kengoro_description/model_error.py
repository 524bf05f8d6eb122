"""Model error of the actual robot against the geometric model, per muscle, across the workspace.

Lengths are compared as the robot sees them: the actual wire length is calibrated so that at the
calibration posture it equals the geometric model's length (as the encoders are)."""

import argparse

import mujoco
import numpy as np

from .description import RobotDescription, load_description
from .geometric_model import GeometricModel
from .mjcf import build_mjcf


def workspace_samples(description: RobotDescription, samples: int, seed: int = 0) -> np.ndarray:
    """Joint postures (rad) covering the joint ranges: a grid for one joint, seeded uniform samples
    otherwise. Rows are postures in joint order."""
    lower, upper = description.joint_lower, description.joint_upper
    if len(lower) == 1:
        return np.linspace(lower, upper, samples)
    return np.random.default_rng(seed).uniform(lower, upper, size=(samples, len(lower)))


def actual_lengths(description: RobotDescription, postures: np.ndarray, model_error_scale: float = 1.0):
    """MuJoCo tendon lengths (m) of the actual-robot MJCF at each posture, unstretched wires."""
    return actual_paths(description, postures, model_error_scale)[0]


def actual_paths(description: RobotDescription, postures: np.ndarray, model_error_scale: float = 1.0):
    """MuJoCo tendon lengths (m, postures x muscles) and moment arms dl/dtheta (m/rad, postures x muscles x
    joints, the description's joints) of the actual-robot MJCF at each posture, unstretched wires."""
    model = mujoco.MjModel.from_xml_string(build_mjcf(description, 'actual', model_error_scale))
    data = mujoco.MjData(model)
    lengths = np.empty((len(postures), model.ntendon))
    moments = np.empty((len(postures), model.ntendon, len(description.joints)))
    dense = np.zeros((model.ntendon, model.nv))
    # The joints' own addresses: a floating root (the body's pelvis) has 7 more positions, left at qpos0.
    address = [model.joint(name).qposadr[0] for name in description.joint_names]
    dofs = [model.joint(name).dofadr[0] for name in description.joint_names]
    for row, q in enumerate(postures):
        data.qpos[:] = model.qpos0
        data.qpos[address] = q
        mujoco.mj_kinematics(model, data)
        mujoco.mj_comPos(model, data)
        mujoco.mj_tendon(model, data)
        lengths[row] = data.ten_length
        mujoco.mju_sparse2dense(dense, data.ten_J, model.ten_J_rownnz, model.ten_J_rowadr, model.ten_J_colind)
        moments[row] = dense[:, dofs]
    return lengths, moments


def calibrated_error(description: RobotDescription, postures: np.ndarray, model_error_scale: float = 1.0):
    """Calibrated actual length minus geometric model length (m) at each posture: postures x muscles."""
    gm = GeometricModel(description)
    calibration = description.calibration_vector()
    actual = actual_lengths(description, np.vstack([calibration, postures]), model_error_scale)
    actual = actual[1:] - actual[0] + gm.muscle_lengths(calibration)
    return actual - np.array([gm.muscle_lengths(q) for q in postures])


def model_error(description: RobotDescription, samples: int = 181, model_error_scale: float = 1.0) -> dict:
    """Per muscle: max and RMS of (calibrated actual length - geometric model length), in m."""
    error = calibrated_error(description, workspace_samples(description, samples), model_error_scale)
    return {name: {'max_abs': float(np.max(np.abs(error[:, i]))), 'rms': float(np.sqrt(np.mean(error[:, i] ** 2)))}
            for i, name in enumerate(description.muscle_names)}


def main(argv=None):
    parser = argparse.ArgumentParser(description='Model error of the actual robot per muscle (mm).')
    parser.add_argument('--model', default='elbow')
    parser.add_argument('--samples', type=int, default=181)
    parser.add_argument('--model-error-scale', type=float, default=1.0)
    args = parser.parse_args(argv)
    report = model_error(load_description(args.model), args.samples, args.model_error_scale)
    print('| muscle | max error (mm) | RMS error (mm) |\n|---|---|---|')
    for name, row in report.items():
        print(f'| {name} | {row["max_abs"] * 1e3:.2f} | {row["rms"] * 1e3:.2f} |')


if __name__ == '__main__':
    main()
