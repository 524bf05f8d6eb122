"""run_faults: crash each controller process in the middle of a real-time run, restart it, and measure what
the muscle modules did and how long the graph took to recover. `make faults` runs every scenario.

    run_faults [--scenarios motor_current_controller controllers ...] [--sched-priority 50]
               [--output results/faults]

The scenarios and their measurement are ``fault_runner``'s. Writes ``faults.json`` (the model, the target, the
control rate and each scenario's result) and ``faults.md`` (``fault_tables``), and prints the table."""

import argparse
import json
import sys

from aic_common.ros_domain import graph_domain

from .fault_runner import MODEL, SCENARIOS, ScenarioError, run_scenarios
from .fault_tables import fault_table
from .graph_tools import add_graph_tool_arguments, parse_graph_tool_options, results_dir, run_with_node


def build_parser():
    parser = argparse.ArgumentParser(prog='run_faults', description=__doc__.split('\n\n')[0])
    parser.add_argument('--scenarios', nargs='+', choices=list(SCENARIOS), default=list(SCENARIOS),
                        help='processes to kill, one scenario each (default: all); controllers is the '
                             "composed layout's container of every controller")
    add_graph_tool_arguments(parser, 'faults', layout=False)
    parser.add_argument('--control-rate', type=float, default=500.0, help='control rate of the sim (Hz)')
    parser.add_argument('--target', type=float, default=-45.0, help='elbow target (deg)')
    parser.add_argument('--tolerance', type=float, default=10.0,
                        help='elbow within this of the target (deg) counts as recovered')
    parser.add_argument('--settle', type=float, default=4.0, help='s before the kill')
    parser.add_argument('--outage', type=float, default=3.0, help='s between the kill and the restart')
    parser.add_argument('--recover', type=float, default=6.0, help='s after the restarted node\'s first output')
    parser.add_argument('--sched-priority', type=int, default=0, choices=range(0, 100), metavar='0-99',
                        help='SCHED_FIFO priority of this runner and every node (0: the default scheduler)')
    parser.add_argument('--restart-retry', type=float, default=20.0,
                        help='s without output after which the restarted node is restarted again')
    return parser


def main(args=None):
    parser = build_parser()
    options = parse_graph_tool_options(parser, args)
    output_dir = results_dir(options, 'faults')
    results = []
    with graph_domain() as domain_id:
        print(f'[faults] ROS_DOMAIN_ID={domain_id}', flush=True)
        status = run_with_node('run_faults', lambda node: run_scenarios(node, options, output_dir, results),
                               (ScenarioError,), args)
    (output_dir / 'faults.json').write_text(json.dumps({'model': MODEL, 'target_deg': options.target,
                                                        'control_rate_hz': options.control_rate,
                                                        'scenarios': results}, indent=2))
    table = fault_table(results)
    (output_dir / 'faults.md').write_text(f'# Faults ({MODEL}, real time at {options.control_rate:g} Hz, '
                                          f'elbow held at {options.target:g} deg)\n\n{table}\n')
    print(table)
    print(f'\n{output_dir / "faults.md"}, {output_dir / "faults.json"}')
    sys.exit(status)


if __name__ == '__main__':
    main()
