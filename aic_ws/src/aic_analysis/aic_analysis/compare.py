"""compare_results: several runs of one experiment side by side, from their results directories.

    compare_results results/arm_raise_error_0.0 results/arm_raise_error_0.5 results/arm_raise \
        [--parameter model_error_scale] [--plot results/arm_raise_sweep.png]

Each directory is one run_experiment output (its summary.json). The table gives, per run and controller,
the sim parameters it ran with, the peak tension and its muscle, the time above the heat threshold and the
largest shoulder (or other common-range joint) angle every controller of that run reached. With --plot,
the peak tension of each controller against the value of --parameter (a sweep: the runs differ in it)."""

import argparse
import json
import sys
from pathlib import Path

from .reports import _fmt, sim_parameters_text


def load_summaries(directories) -> list:
    """(directory name, summary) per results directory, in the order given; FileNotFoundError naming the
    directory that has no summary.json."""
    runs = []
    for directory in map(Path, directories):
        path = directory / 'summary.json'
        if not path.is_file():
            raise FileNotFoundError(f'{directory}: no summary.json (run_experiment or analyze_experiment first)')
        runs.append((directory.name, json.loads(path.read_text())))
    return runs


def comparison_table(runs) -> str:
    """Markdown: a row per run and controller."""
    lines = ['| run | sim parameters | controller | peak tension (kgf) | muscle | time above threshold (s) | '
             'common-range peak (kgf) |', '|---|---|---|---|---|---|---|']
    for name, summary in runs:
        parameters = sim_parameters_text(summary) or '-'
        common = (summary.get('common_range') or {}).get('peaks', {})
        for controller, r in summary['controllers'].items():
            peak = common.get(controller)
            lines.append(f'| {name} | {parameters} | {controller.upper()} | {_fmt(r.get("peak_tension_kgf"))} | '
                         f'{r.get("peak_tension_muscle", "-")} | {_fmt(r.get("time_above_threshold_s"), 2)} | '
                         f'{_fmt(peak["kgf"]) if peak else "-"} |')
    return '\n'.join(lines)


def sweep_series(runs, parameter: str) -> dict:
    """controller -> sorted [(value of ``parameter``, peak tension kgf)]; ValueError if a run lacks it."""
    series = {}
    for name, summary in runs:
        parameters = summary.get('sim_parameters') or {}
        if parameter not in parameters:
            raise ValueError(f'{name}: ran without sim parameter {parameter!r}')
        for controller, r in summary['controllers'].items():
            series.setdefault(controller, []).append((float(parameters[parameter]), r['peak_tension_kgf']))
    return {c: sorted(points) for c, points in series.items()}


def plot_sweep(series: dict, parameter: str, title: str, path) -> None:
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    figure, axes = plt.subplots(figsize=(6, 4))
    for controller, points in series.items():
        axes.plot([p[0] for p in points], [p[1] for p in points], marker='o', label=controller.upper())
    axes.set_xlabel(parameter)
    axes.set_ylabel('peak tension (kgf)')
    axes.set_title(title)
    axes.grid(True, alpha=0.4)
    axes.legend()
    figure.tight_layout()
    figure.savefig(path, dpi=100)
    plt.close(figure)


def main(args=None):
    parser = argparse.ArgumentParser(prog='compare_results', description=__doc__.split('\n\n')[0])
    parser.add_argument('results', nargs='+', help='results directories (each with a summary.json)')
    parser.add_argument('--parameter', default='model_error_scale', help='sim parameter the runs sweep (--plot)')
    parser.add_argument('--plot', help='write the peak tension against --parameter to this PNG')
    options = parser.parse_args(args)
    try:
        runs = load_summaries(options.results)
        print(comparison_table(runs))
        if options.plot:
            names = sorted({summary['experiment'] for _, summary in runs})
            plot_sweep(sweep_series(runs, options.parameter), options.parameter, ', '.join(names), options.plot)
            print(f'figure: {options.plot}')
    except (FileNotFoundError, ValueError) as error:
        print(f'compare_results: {error}', file=sys.stderr)
        return 1
    return 0


if __name__ == '__main__':
    sys.exit(main())
