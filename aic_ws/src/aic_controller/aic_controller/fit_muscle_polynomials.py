"""fit_muscle_polynomials: fit the muscle length polynomials of a robot model to its geometric model, print
the held-out fit error per muscle (mm) and write the YAML file the nodes load (``polynomial_file``).

    ros2 run aic_controller fit_muscle_polynomials --model elbow --degree 4 --samples 2000 \
        --output config/muscle_polynomials/elbow.yaml
"""

import argparse
import sys

from kengoro_description import MusclePolynomialModel, load_description


def error_table(model) -> str:
    """The per-muscle held-out fit error as a text table in mm."""
    width = max(len(n) for n in model.muscle_names + ['muscle'])
    lines = [f'{"muscle":<{width}}  joints                   rms [mm]   max [mm]']
    for name, joints in zip(model.muscle_names, model.muscle_joints):
        r = model.fit_report[name]
        lines.append(f'{name:<{width}}  {",".join(joints):<22}  {r["rms"] * 1e3:9.4f}  {r["max"] * 1e3:9.4f}')
    return '\n'.join(lines)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--model', default='elbow', help='robot description name or YAML path')
    parser.add_argument('--degree', type=int, default=4, help='total polynomial degree')
    parser.add_argument('--samples', type=int, default=2000, help='random fit postures (plus range corners)')
    parser.add_argument('--seed', type=int, default=0, help='random seed of the sample postures')
    parser.add_argument('--output', required=True, help='YAML file to write')
    args = parser.parse_args(argv)
    description = load_description(args.model)
    model = MusclePolynomialModel.fit(description, args.degree, args.samples, args.seed)
    print(f'model {description.name}: degree {args.degree}, {args.samples} samples (seed {args.seed}), '
          f'error on {model.fit_report["_held_out_samples"]} held-out postures')
    print(error_table(model))
    model.save(args.output)
    print(f'wrote {args.output}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
