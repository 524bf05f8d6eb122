"""What every tool that starts its own graph (run_experiment, run_faults, run_bench) shares: its options
(--output, --launcher, --startup-timeout, --param, --layout) and the launcher's arguments from them, the
results directory, an rclpy node to work with, and spinning it until a condition holds."""

import os
import sys
import time
from pathlib import Path

import rclpy
from rclpy.executors import ExternalShutdownException

POLL_PERIOD = 0.05
"""Wall time (s) between checks while waiting."""


LAYOUTS = ('composed', 'separate')
"""launch_graph.sh's --layout: which nodes share a process."""


def add_graph_tool_arguments(parser, results: str, layout: bool = True) -> None:
    """The options every tool that starts its own graph has: --output (default results/``results``),
    --launcher, --startup-timeout, --param and, with ``layout``, --layout (``launcher_arguments`` passes
    them on; a tool whose graphs each choose their layout has none)."""
    parser.add_argument('--output', help=f'results directory (default results/{results})')
    parser.add_argument('--launcher', help='graph launcher (default $AIC_ROOT/scripts/launch_graph.sh)')
    parser.add_argument('--startup-timeout', type=float, default=60.0,
                        help='wall seconds to wait for the graph to come up')
    parser.add_argument('--param', dest='node_param', action='append', default=[], metavar='NAME:=VALUE',
                        help='a parameter for every node of the graph (repeatable), e.g. sched_priority:=50')
    if layout:
        parser.add_argument('--layout', choices=LAYOUTS,
                            help="composed: the controllers in one process; separate: every node its own; "
                                 "default: the launcher's (composed, or $AIC_LAYOUT)")


def launcher_arguments(options) -> list:
    """The launcher's arguments for ``--param`` (each one to every node) and ``--layout``."""
    words = [word for parameter in options.node_param for word in ('--param', parameter)]
    return words + (['--layout', options.layout] if getattr(options, 'layout', None) else [])


def parse_graph_tool_options(parser, args):
    """A graph tool's options (ROS arguments removed) with ``launcher`` resolved."""
    options = parser.parse_args(rclpy.utilities.remove_ros_args(sys.argv if args is None else args)[1:])
    options.launcher = options.launcher or str(aic_root() / 'scripts' / 'launch_graph.sh')
    return options


def results_dir(options, name: str) -> Path:
    """``--output``, else $AIC_ROOT/results/``name``; made if missing."""
    path = Path(options.output or aic_root() / 'results' / name).resolve()
    path.mkdir(parents=True, exist_ok=True)
    return path


def aic_root() -> Path:
    return Path(os.environ.get('AIC_ROOT', '.'))


def run_with_node(node_name: str, work, errors: tuple, args=None) -> int:
    """Run ``work(node)`` with an rclpy node of its own; the exit status: 0, 1 when it raised one of
    ``errors`` (printed), 130 when interrupted."""
    rclpy.init(args=args)
    node = rclpy.create_node(node_name)
    try:
        work(node)
    except errors as error:
        print(f'{node_name}: {error}', file=sys.stderr)
        return 1
    except (KeyboardInterrupt, ExternalShutdownException):
        print(f'{node_name}: interrupted', file=sys.stderr)
        return 130
    finally:
        if rclpy.ok():
            node.destroy_node()
        rclpy.try_shutdown()
    return 0


def spin_until(node, condition, timeout: float, check=None, period: float = POLL_PERIOD) -> bool:
    """Spin ``node`` until ``condition()`` holds (True) or ``timeout`` s of wall time pass (False); ``check()``
    runs before every turn and raises to abort (the graph stopped)."""
    deadline = time.monotonic() + timeout
    while not condition():
        if check is not None:
            check()
        if time.monotonic() > deadline:
            return False
        rclpy.spin_once(node, timeout_sec=period)
    return True


def spin_for(node, seconds: float, check=None, period: float = POLL_PERIOD) -> None:
    """Spin ``node`` for ``seconds`` of wall time, ``check()`` before every turn (see ``spin_until``)."""
    spin_until(node, lambda: False, seconds, check, period)
