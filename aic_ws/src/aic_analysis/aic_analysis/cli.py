"""analyze_experiment: the summary (Markdown + JSON) and the figures of an experiment from its bags.

    analyze_experiment --experiment results/elbow/experiment.yaml [--results results/elbow] [--controllers jaic msc]

``run_analysis`` (also what run_experiment ends with) reads <results>/<controller>.mcap, computes the metrics
(``metrics``), writes summary.json, summary.md (``reports``) and the figure (``figures``)."""

import argparse
import json
from pathlib import Path

from aic_bags.reader import read_bag

from .experiment import CONTROLLERS, load_experiment
from .figures import plot_all_muscles, plot_dangling, plot_experiment
from .metrics import analyze_experiment
from .reports import printed_summary, summary_markdown


def run_analysis(experiment, results_dir, controllers=None) -> dict:
    """Read results_dir/<controller>.mcap for each controller that has one, write summary.md,
    summary.json and <name>.png into results_dir; return the summary."""
    results_dir = Path(results_dir)
    bags = {}
    for controller in controllers or experiment.controllers:
        path = results_dir / f'{controller}.mcap'
        if path.is_file():
            bags[controller] = read_bag(path)
    if not bags:
        raise FileNotFoundError(f'no bags (<controller>.mcap) in {results_dir}')
    summary = analyze_experiment(experiment, bags)
    (results_dir / 'summary.json').write_text(json.dumps(summary, indent=2) + '\n')
    (results_dir / 'summary.md').write_text(summary_markdown(summary))
    if experiment.analysis.get('figure') == 'all_muscles':
        plot_all_muscles(experiment, bags, results_dir / f'{experiment.name}.png')
    elif experiment.analysis.get('figure') == 'dangling':
        plot_all_muscles(experiment, bags, results_dir / f'{experiment.name}.png')
        plot_dangling(experiment, bags, results_dir / f'{experiment.name}_temperature.png')
    else:
        plot_experiment(experiment, bags, results_dir / f'{experiment.name}.png')
    return summary


def main(args=None):
    parser = argparse.ArgumentParser(prog='analyze_experiment',
                                     description='Summary and figure of an experiment from its bags.')
    parser.add_argument('--experiment', required=True, help='experiment YAML file')
    parser.add_argument('--results', help='directory of the bags (default results/<name>)')
    parser.add_argument('--controllers', nargs='+', choices=CONTROLLERS)
    options = parser.parse_args(args)
    experiment = load_experiment(options.experiment)
    summary = run_analysis(experiment, options.results or f'results/{experiment.name}', options.controllers)
    print(printed_summary(summary))


if __name__ == '__main__':
    main()
