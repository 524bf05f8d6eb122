"""``make bench``: the graph's speed measured side by side with what the ROS 2 transport itself allows.

    run_bench [--models elbow arm body] [--layouts composed separate] [--rate 500] [--viewer] [--learn]

The measurement is ``bench``'s. Writes ``bench.json`` (``bench_results``: its layout, read by other tools),
``bench.png`` (``bench_figure``) and ``bench.md`` (``bench_tables``), and prints the tables. A benchmark, not
a test: nothing here asserts a speed."""

import argparse
import json
import sys

from aic_common.ros_domain import graph_domain

from .bench import SEARCH_RATES, run
from .bench_figure import plot
from .bench_tables import summary_table
from .graph_tools import LAYOUTS, add_graph_tool_arguments, parse_graph_tool_options, results_dir, run_with_node


def build_parser():
    parser = argparse.ArgumentParser(prog='run_bench', description=__doc__.split('\n\n')[0])
    parser.add_argument('--models', nargs='+', default=['elbow', 'arm', 'body'])
    add_graph_tool_arguments(parser, 'bench')
    parser.add_argument('--layouts', nargs='+', choices=LAYOUTS,
                        help='the layouts every graph measurement runs in, in this order (default: '
                             f'{" ".join(LAYOUTS)}; --layout L is --layouts L)')
    parser.add_argument('--lockstep-seconds', type=float, default=20.0,
                        help='wall seconds measured in lockstep')
    parser.add_argument('--realtime-seconds', type=float, default=60.0,
                        help='wall seconds measured in real time (the issue\'s target is stated for 600)')
    parser.add_argument('--rate', type=float, default=500.0, help='real-time control rate (Hz)')
    parser.add_argument('--warmup', type=float, default=3.0,
                        help='wall seconds after the target before measuring')
    parser.add_argument('--baseline-ticks', type=int, default=3000, help='relay-chain ticks timed per model')
    parser.add_argument('--search-seconds', type=float, default=60.0,
                        help='wall seconds a rate must hold in the rate search (0: no search)')
    parser.add_argument('--search-rates', type=float, nargs='+', default=list(SEARCH_RATES),
                        help='the rates (Hz) the search may try')
    parser.add_argument('--viewer', action='store_true',
                        help='run every graph with the sim\'s live viewer open (needs a display)')
    parser.add_argument('--learn', action='store_true',
                        help='run every graph with the muscle-model learner on (launch_graph.sh --learn): what '
                             'online learning costs the control loop')
    return parser


def parse_options(args=None):
    """run_bench's options, ``layouts`` resolved: --layouts, else --layout alone, else every layout."""
    parser = build_parser()
    options = parse_graph_tool_options(parser, args)
    if options.layouts and options.layout:
        parser.error('give --layouts or --layout, not both')
    options.layouts = list(dict.fromkeys(options.layouts or ([options.layout] if options.layout else LAYOUTS)))
    return options


def main(args=None):
    options = parse_options(args)
    output_dir = results_dir(options, 'bench')
    result = {}
    with graph_domain() as domain_id:
        print(f'[bench] ROS_DOMAIN_ID={domain_id}, results in {output_dir}', flush=True)
        status = run_with_node('run_bench', lambda node: result.update(run(node, options, output_dir)),
                               (RuntimeError,), args)
    if status:
        sys.exit(status)
    (output_dir / 'bench.json').write_text(json.dumps(result, indent=2))
    plot(result, output_dir / 'bench.png')
    table = summary_table(result)
    extras = ''.join(text for key, text in (('viewer', ', the live viewer open'), ('learning', ', the learner on'))
                     if result[key])
    (output_dir / 'bench.md').write_text(f'# Bench ({result["machine"]}{extras})\n\n{table}\n')
    print(table)
    print(f'\n{output_dir / "bench.json"}, {output_dir / "bench.png"}, {output_dir / "bench.md"}')


if __name__ == '__main__':
    main()
