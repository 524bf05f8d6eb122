"""run_experiment: run an experiment with each controller, record it, analyse it.

    run_experiment --experiment config/experiments/elbow.yaml [--controllers jaic msc] [--output results/elbow]
                   [--sim-param model_error_scale:=0.5 ...]

The run is ``experiment_runner``'s; the analysis, aic_analysis' ``run_analysis``; the video, aic_render's
render_experiment."""

import argparse
import sys

import yaml

from aic_analysis.cli import run_analysis
from aic_analysis.experiment import CONTROLLERS, parse_experiment
from aic_analysis.reports import printed_summary
from aic_common.ros_domain import graph_domain

from .experiment_runner import ControllerRun, GraphError, experiment_as_run, run_follow_ups, write_video
from .graph_tools import add_graph_tool_arguments, parse_graph_tool_options, results_dir, run_with_node


def build_parser():
    parser = argparse.ArgumentParser(prog='run_experiment', description=__doc__.split('\n\n')[0])
    parser.add_argument('--experiment', required=True, help='experiment YAML (config/experiments/...)')
    parser.add_argument('--controllers', nargs='+', choices=CONTROLLERS,
                        help='subset of the experiment\'s controllers (default: all of them)')
    parser.add_argument('--sim-param', action='append', default=[], type=sim_parameter, metavar='NAME:=VALUE',
                        help='set a sim parameter over the experiment\'s sim_parameters (repeatable), e.g. '
                             'model_error_scale:=0.5 to run the same experiment on a robot nearer its model')
    add_graph_tool_arguments(parser, '<experiment name>')
    parser.add_argument('--mode', default='lockstep', choices=['lockstep', 'realtime'])
    parser.add_argument('--stall-timeout', type=float, default=30.0,
                        help='wall seconds without sim-clock progress before giving up')
    parser.add_argument('--stop-timeout', type=float, default=30.0,
                        help='wall seconds to wait for the launcher to stop the graph')
    parser.add_argument('--ground-truth-estimate', action='store_true',
                        help='a diagnostic, never a controller (no robot has its true joint angles): the '
                             'controller node reads /ground_truth/joint_states in place of '
                             '/estimated_joint_states, which separates what the estimate does from what the '
                             'decision does; the EKF runs and is recorded as ever (the file\'s '
                             '"diagnostic: {ground_truth_estimate: true}", kept in experiment.yaml and the summary)')
    parser.add_argument('--no-video', action='store_true',
                        help='no video and stills of the run (they are rendered from the bags after the analysis)')
    return parser


def sim_parameter(text: str) -> tuple:
    """'name:=value' -> (name, value), the value read as YAML (0.5 -> float, true -> bool)."""
    name, separator, value = text.partition(':=')
    if not separator or not name:
        raise argparse.ArgumentTypeError(f'expected name:=value, got {text!r}')
    return name, yaml.safe_load(value)


def main(args=None):
    options = parse_graph_tool_options(build_parser(), args)
    data = experiment_as_run(options.experiment, options.sim_param)
    if options.ground_truth_estimate:
        data['diagnostic'] = {'ground_truth_estimate': True}
    experiment = parse_experiment(data)
    controllers = options.controllers or list(experiment.controllers)
    output_dir = results_dir(options, experiment.name)
    (output_dir / 'experiment.yaml').write_text(
        f'# {experiment.name} as run_experiment ran it (from {options.experiment})\n'
        + yaml.safe_dump(data, sort_keys=False))
    with graph_domain() as domain_id:
        print(f'{experiment.name}: {len(experiment.targets())} targets, {experiment.duration:.2f} s sim time, '
              f'controllers {", ".join(controllers)}, ROS_DOMAIN_ID={domain_id}, results in {output_dir}',
              flush=True)
        status = run_with_node('run_experiment', lambda node: [
            ControllerRun(experiment, controller, output_dir, options).run(node) for controller in controllers],
            (GraphError,), args)
    if status:
        sys.exit(status)
    summary = run_analysis(experiment, output_dir, controllers)
    print()
    print(printed_summary(summary))
    print(f'\nsummary: {output_dir / "summary.md"}, {output_dir / "summary.json"}; '
          f'figure: {output_dir / (experiment.name + ".png")}')
    if experiment.learning.get('then'):
        run_follow_ups(experiment, output_dir, controllers[0], options, args)
    if not options.no_video:
        write_video(output_dir, controllers)


if __name__ == '__main__':
    main()
