"""The model-error report of a model with one joint (docs/myo_elbow_model.md), generated from its description:
per muscle, the geometric model's length and moment arm against the actual robot's wire path over the joint
range, and at the postures of an experiment. A test keeps the committed document equal to this output.

    model_error_doc --model myo_elbow \\
        --polynomials config/muscle_polynomials/myo_elbow.yaml --path-deg 0 30 60 90 > docs/myo_elbow_model.md
"""

import argparse

import numpy as np

from kengoro_description.description import RobotDescription, load_description, load_raw
from kengoro_description.geometric_model import GeometricModel
from kengoro_description.model_error import actual_paths, workspace_samples
from kengoro_description.muscle_polynomial import MusclePolynomialModel


def _mm(value: float, digits: int = 2, sign: str = '') -> str:
    """Millimetres of a value in m, without a minus sign on a value that rounds to zero."""
    text = f'{value * 1e3:{sign}.{digits}f}'
    return text.replace('-', '+' if sign else '') if float(text) == 0.0 else text


SAMPLES = 181
"""Postures over the joint range the maxima and RMS are taken over (every 0.72 deg on a 130 deg range)."""


def error_over_range(description: RobotDescription, postures: np.ndarray) -> dict:
    """Per muscle (arrays over ``postures``): calibrated actual minus geometric length (m), actual and
    geometric moment arm (m/rad, first joint), the actual minus geometric length at calibration (m)."""
    gm = GeometricModel(description)
    calibration = description.calibration_vector()
    lengths, moments = actual_paths(description, np.vstack([calibration, postures]))
    geometric = np.array([gm.muscle_lengths(q) for q in np.vstack([calibration, postures])])
    jacobian = np.array([gm.muscle_jacobian(q)[:, 0] for q in postures])
    error = (lengths[1:] - lengths[0]) - (geometric[1:] - geometric[0])
    return {'length_error': error, 'actual_moment': moments[1:, :, 0], 'geometric_moment': jacobian,
            'calibration_offset': lengths[0] - geometric[0], 'geometric_length': geometric[1:]}


def _wraps(description: RobotDescription, muscle: str) -> str:
    obstacles = {o.name: o for o in description.actual_robot.obstacles}
    items = [f'{w.obstacle} ({obstacles[w.obstacle].type}, r {obstacles[w.obstacle].radius * 1e3:.0f} mm, '
             f'segment {w.segment}{"" if w.side is None else ", side site"})'
             for w in description.actual_robot.wraps if w.muscle == muscle]
    return '; '.join(items) or 'none'


def report(description: RobotDescription, polynomials: MusclePolynomialModel = None, path_deg=()) -> str:
    if len(description.joints) != 1:
        raise ValueError('the report is written for a model with one joint')
    joint = description.joints[0]
    raw = load_raw(description.name)
    source = raw.get('mjcf_import', {})
    postures = workspace_samples(description, SAMPLES)
    over = error_over_range(description, postures)
    mid = over['geometric_moment'][len(postures) // 2]
    lines = [f'# The {description.name} model and its model error', '',
             f'Generated from `models/{description.name}.yaml` by `model_error_doc '
             f'--model {description.name}` (do not edit; `test_model_error_doc` keeps it equal to the output).']
    if source:
        lines += [f'The description is imported from `{source.get("package", "")}{":" if source.get("package") else ""}'
                  f'{source["path"]}` by `kengoro_description.mjcf_import`: bodies, inertias, the hinge and its '
                  'range from the MJCF; each tendon\'s sites are the geometric model\'s route (straight segments); '
                  'the wrapping geoms are the actual robot\'s only. The MJCF\'s muscle actuators are replaced by '
                  f'the muscle modules of `{source.get("module_from", description.name)}`.']
    lines += ['', '## Bodies and joint', '',
              'Frames are the world\'s at the MJCF\'s reference pose (z up), each at its hinge\'s anchor.', '',
              '| body | parent | mass (kg) | joint |', '|---|---|---|---|']
    for b in description.bodies:
        lines.append(f'| {b.name} | {b.parent} | {b.mass:.3f} | {", ".join(j.name for j in b.joints) or "fixed"} |')
    lines += ['', f'`{joint.name}`: axis ({", ".join(f"{v:.4f}" for v in joint.axis)}), range '
              f'{np.degrees(joint.range[0]):.1f} to {np.degrees(joint.range[1]):.1f} deg, damping '
              f'{joint.damping:g} N m s/rad, armature {joint.armature:g} kg m^2; calibration at '
              f'{np.degrees(description.calibration_vector()[0]):.1f} deg.', '',
              '## Muscles', '',
              'Role: the sign of the geometric moment arm at mid-range (a muscle that shortens as the angle grows '
              'pulls it up).', '',
              '| muscle | route points | origin -> insertion | wraps (actual robot only) | role |',
              '|---|---|---|---|---|']
    for k, m in enumerate(description.muscles):
        role = f'{joint.name} up' if mid[k] < 0 else f'{joint.name} down'
        lines.append(f'| {m.name} | {len(m.route)} | {m.route[0].body} -> {m.route[-1].body} | '
                     f'{_wraps(description, m.name)} | {role} |')
    error, actual_m, geometric_m = over['length_error'], over['actual_moment'], over['geometric_moment']
    lines += ['', '## Model error over the joint range', '',
              f'{SAMPLES} postures from {np.degrees(joint.range[0]):.1f} to {np.degrees(joint.range[1]):.1f} deg. '
              'Length error: the actual wire path (MuJoCo\'s tendon length of the actual robot\'s MJCF, the '
              'original\'s) calibrated at the calibration posture, as the encoders are, minus the geometric '
              'model\'s length. Offset at calibration: what the calibration removes (a wrap over a bone that '
              'does not move with the joint). Moment arm dl/dtheta: MuJoCo\'s of the actual path against the '
              'geometric model\'s.', '',
              '| muscle | length error max (mm) | RMS (mm) | offset at calibration (mm) | moment arm geometric, '
              'range (mm/rad) | actual, range (mm/rad) | moment-arm error max (mm/rad) | RMS (mm/rad) |',
              '|---|---|---|---|---|---|---|---|']
    for k, name in enumerate(description.muscle_names):
        d_moment = actual_m[:, k] - geometric_m[:, k]
        lines.append(f'| {name} | {np.max(np.abs(error[:, k])) * 1e3:.2f} | '
                     f'{np.sqrt(np.mean(error[:, k] ** 2)) * 1e3:.2f} | {_mm(over["calibration_offset"][k])} | '
                     f'{geometric_m[:, k].min() * 1e3:.1f} .. {geometric_m[:, k].max() * 1e3:.1f} | '
                     f'{actual_m[:, k].min() * 1e3:.1f} .. {actual_m[:, k].max() * 1e3:.1f} | '
                     f'{np.max(np.abs(d_moment)) * 1e3:.2f} | {np.sqrt(np.mean(d_moment ** 2)) * 1e3:.2f} |')
    if path_deg:
        at = error_over_range(description, np.radians(np.asarray(path_deg, dtype=float))[:, None])
        lines += ['', '## Along the experiment\'s path', '',
                  'Per posture: calibrated length error (mm) and moment arm, geometric / actual (mm/rad).', '',
                  '| muscle | ' + ' | '.join(f'{p:g} deg' for p in path_deg) + ' |',
                  '|---|' + '---|' * len(path_deg)]
        for k, name in enumerate(description.muscle_names):
            cells = [f'{_mm(at["length_error"][i, k], sign="+")} mm, {at["geometric_moment"][i, k] * 1e3:.1f} / '
                     f'{at["actual_moment"][i, k] * 1e3:.1f}' for i in range(len(path_deg))]
            lines.append(f'| {name} | ' + ' | '.join(cells) + ' |')
    if polynomials is not None:
        lines += ['', '## Muscle length polynomials', '',
                  f'Degree {polynomials.degree}, fitted to the geometric model as for the other models '
                  f'(`fit_muscle_polynomials`); error on {polynomials.fit_report.get("_held_out_samples")} '
                  'held-out postures:', '', '| muscle | RMS (mm) | max (mm) |', '|---|---|---|']
        for name in polynomials.muscle_names:
            r = polynomials.fit_report[name]
            lines.append(f'| {name} | {r["rms"] * 1e3:.4f} | {r["max"] * 1e3:.4f} |')
    module = description.module
    lines += ['', '## Muscle modules', '',
              f'Every muscle: {module.gear_ratio:g}:1 gear, {module.pulley_radius * 1e3:g} mm pulley, load cell '
              f'to {module.load_cell_limit / 9.80665:.0f} kgf, limiter at {module.tension_limit / 9.80665:.0f} kgf, '
              f'T_bias {module.bias_tension / 9.80665:g} kgf. The sim pre-tensions each wire to T_bias at the '
              'calibration posture, its rest length the wire path there.', '']
    return '\n'.join(lines)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--model', default='myo_elbow')
    parser.add_argument('--polynomials', default='', help='the model\'s polynomial file, for its fit error')
    parser.add_argument('--path-deg', type=float, nargs='*', default=[], help='postures of the experiment (deg)')
    args = parser.parse_args(argv)
    polynomials = MusclePolynomialModel.load(args.polynomials) if args.polynomials else None
    print(report(load_description(args.model), polynomials, args.path_deg), end='')


if __name__ == '__main__':
    main()
