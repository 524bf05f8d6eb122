"""What the joint-angle EKF sees on recorded runs, and which noise parameters the recordings support. No
rclpy.

Each bag's /muscle_states (every tick it holds) is replayed offline through the EKF
(aic_estimator.innovation_replay), group by group as the node runs it, with the polynomial model the graph
used; the estimate is compared with the bag's /ground_truth/joint_states at the same stamps. Per run and per
choice of noise parameters: the RMS and largest angle error per joint, the mean NIS against its degrees of
freedom (1 if the noise model is right), the innovations' autocorrelation at lag 1 (0 if white) and the
log-likelihood of the recording (the maximum-likelihood identification takes the highest).

The model's floor (``--floor``): at every ``--floor-stride``-th tick, the joint angles that fit that tick's
measured lengths best with the polynomial model (least squares within the joint limits, started at the true
angles), against the truth. No filter and no noise setting can do better on average than the posture the
model itself reads from the lengths: the floor is the geometric model's error seen as joint angles.

usage: ekf_noise BAG [BAG ...] --robot arm [--polynomial-file F] [--acceleration-noise 10 50 ...]
       [--length-noise ...] [--velocity-noise ...] [--floor] [--floor-stride 50] [--json OUT]"""

import argparse
import itertools
import json
from pathlib import Path

import numpy as np
from scipy.optimize import least_squares

from aic_bags.reader import columns, common_ticks, read_bag
from aic_estimator.ekf import NODE_NOISE, JointAngleEKF
from aic_estimator.innovation_replay import normalised_autocorrelation, replay
from kengoro_description import load_description
from kengoro_description.muscle_polynomial import load_or_fit


def recorded_measurements(bag, description):
    """(stamps ns, lengths (T, m) m, velocities (T, m) m/s, true angles (T, n) rad) at the stamps both the
    states and the ground truth hold, in the description's muscle and joint order."""
    states, truth = bag['/muscle_states'], bag['/ground_truth/joint_states']
    common, (in_states, in_truth) = common_ticks([states, truth])
    muscles = description.muscle_names
    return (common, columns(states, 'length', muscles)[in_states], columns(states, 'velocity', muscles)[in_states],
            columns(truth, 'position', description.joint_names)[in_truth])


def replay_run(description, polynomial, measurements, noise: dict) -> dict:
    """One run through the EKF with ``noise`` (the node's parameters): per joint RMS and largest error
    (deg), and over every group the mean NIS per degree of freedom, the lag-1 autocorrelation and the
    log-likelihood."""
    stamps, lengths, velocities, truth = measurements
    parameters = {**NODE_NOISE, **noise}
    estimate = np.zeros_like(truth)
    nis_per_dof, whiteness, log_likelihood = [], [], 0.0
    start = description.calibration_vector()
    for joints, muscles in description.muscle_groups():
        if not len(muscles):
            estimate[:, joints] = start[joints]
            continue
        ekf = JointAngleEKF(polynomial.subset(joints, muscles), description.joint_lower[joints],
                            description.joint_upper[joints], start[joints], **parameters)
        result = replay(ekf, stamps, lengths[:, muscles], velocities[:, muscles])
        estimate[:, joints] = result.angles
        nis_per_dof.append(result.nis[1:].mean() / result.degrees_of_freedom)
        whiteness.append(normalised_autocorrelation(result.innovations[1:], [1])[0])
        log_likelihood += result.log_likelihood
    error = np.degrees(estimate - truth)
    return {'noise': parameters,
            'rms_error_deg': dict(zip(description.joint_names, np.sqrt(np.mean(error ** 2, axis=0)).tolist())),
            'max_error_deg': dict(zip(description.joint_names, np.abs(error).max(axis=0).tolist())),
            'nis_per_dof': float(np.mean(nis_per_dof)), 'lag1_autocorrelation': float(np.mean(whiteness)),
            'log_likelihood': float(log_likelihood), 'ticks': int(len(stamps))}


def model_floor(description, polynomial, measurements, stride: int = 50) -> dict:
    """Per joint, the RMS and largest error (deg) of the angles that fit each ``stride``-th tick's lengths
    best (least squares, within the joint limits) against the true angles (module docstring)."""
    stamps, lengths, _, truth = measurements
    lower, upper = np.asarray(description.joint_lower), np.asarray(description.joint_upper)
    errors = []
    for i in range(0, len(stamps), max(int(stride), 1)):
        start = np.clip(truth[i], lower + 1e-9, upper - 1e-9)
        fit = least_squares(lambda q, measured=lengths[i]: polynomial.lengths(q) - measured, start,
                            jac=polynomial.jacobian, bounds=(lower, upper))
        errors.append(np.degrees(fit.x - truth[i]))
    errors = np.array(errors)
    return {'rms_error_deg': dict(zip(description.joint_names, np.sqrt(np.mean(errors ** 2, axis=0)).tolist())),
            'max_error_deg': dict(zip(description.joint_names, np.abs(errors).max(axis=0).tolist())),
            'ticks': int(len(errors))}


def floor_table(floors: list) -> str:
    """Markdown: one row per bag and joint, the model's floor."""
    lines = ['| bag | joint | floor RMS (deg) | floor largest (deg) | ticks fitted |', '|---|---|---|---|---|']
    for f in floors:
        for joint, rms in f['rms_error_deg'].items():
            lines.append(f'| {Path(f["bag"]).parent.name}/{Path(f["bag"]).name} | {joint} | {rms:.2f} | '
                         f'{f["max_error_deg"][joint]:.2f} | {f["ticks"]} |')
    return '\n'.join(lines)


def noise_grid(args) -> list:
    """Every combination of the noise values the command line names (the node's value where none)."""
    axes = {name: values for name, values in (('acceleration_noise', args.acceleration_noise),
                                              ('length_noise', args.length_noise),
                                              ('velocity_noise', args.velocity_noise)) if values}
    return [dict(zip(axes, values)) for values in itertools.product(*axes.values())] or [{}]


def table(results: list) -> str:
    """Markdown: one row per bag and noise choice."""
    lines = ['| bag | acceleration_noise (rad/s^2) | length_noise (m) | velocity_noise (m/s) | worst RMS error '
             '(deg) | NIS / dof | lag-1 autocorrelation | log-likelihood |', '|---|---|---|---|---|---|---|---|']
    for r in results:
        worst = max(r['rms_error_deg'], key=r['rms_error_deg'].get)
        n = r['noise']
        lines.append(f'| {Path(r["bag"]).parent.name}/{Path(r["bag"]).name} | {n["acceleration_noise"]:g} | '
                     f'{n["length_noise"]:g} | {n["velocity_noise"]:g} | '
                     f'{r["rms_error_deg"][worst]:.2f} ({worst}) | {r["nis_per_dof"]:.2f} | '
                     f'{r["lag1_autocorrelation"]:.3f} | {r["log_likelihood"]:.6g} |')
    return '\n'.join(lines)


def main(args=None):
    parser = argparse.ArgumentParser(prog='ekf_noise', description=__doc__.split('\n\n')[0])
    parser.add_argument('bags', nargs='+', type=Path)
    parser.add_argument('--robot', required=True, help='robot model of the runs (elbow, arm, body, ...)')
    parser.add_argument('--polynomial-file', default='', help="the graph's polynomial YAML ('' = fit)")
    parser.add_argument('--acceleration-noise', type=float, nargs='*', default=[])
    parser.add_argument('--length-noise', type=float, nargs='*', default=[])
    parser.add_argument('--velocity-noise', type=float, nargs='*', default=[])
    parser.add_argument('--floor', action='store_true', help="also the model's floor (module docstring)")
    parser.add_argument('--floor-stride', type=int, default=50, help='fit every n-th tick for the floor')
    parser.add_argument('--json', type=Path, help='write the results here as well')
    options = parser.parse_args(args)
    description = load_description(options.robot)
    polynomial = load_or_fit(description, options.polynomial_file)
    results, floors = [], []
    for path in options.bags:
        measurements = recorded_measurements(read_bag(path, ['/muscle_states', '/ground_truth/joint_states']),
                                             description)
        if options.floor:
            floors.append({'bag': str(path), **model_floor(description, polynomial, measurements,
                                                           options.floor_stride)})
        for noise in noise_grid(options):
            results.append({'bag': str(path), **replay_run(description, polynomial, measurements, noise)})
            print(table(results[-1:]).splitlines()[-1], flush=True)
    print(table(results))
    if floors:
        print('\n' + floor_table(floors))
    if options.json:
        options.json.write_text(json.dumps({'replays': results, 'floors': floors}, indent=1))


if __name__ == '__main__':
    main()
