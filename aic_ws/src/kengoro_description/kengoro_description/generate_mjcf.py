"""Write the geometric-model and actual-robot MJCF of a model, e.g. to inspect them in MuJoCo's viewer."""

import argparse
from pathlib import Path

from .description import load_description
from .mjcf import build_mjcf


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument('--model', default='elbow')
    parser.add_argument('--model-error-scale', type=float, default=1.0)
    parser.add_argument('--output-dir', default='.')
    args = parser.parse_args(argv)
    description = load_description(args.model)
    out = Path(args.output_dir)
    out.mkdir(parents=True, exist_ok=True)
    for variant in ('geometric', 'actual'):
        path = out / f'{description.name}_{variant}.xml'
        path.write_text(build_mjcf(description, variant, args.model_error_scale))
        print(path)


if __name__ == '__main__':
    main()
