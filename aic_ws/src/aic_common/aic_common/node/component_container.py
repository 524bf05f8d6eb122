"""component_container: several nodes of the graph in one process, on one executor (ROS 2's composition,
done for rclpy; the command line: aic_common.node.composition).

    component_container --node joint_angle_ekf --ros-args --params-file config/joint_angle_ekf.yaml -- \\
                        --node muscle_stiffness_controller --ros-args -p lockstep:=true

Each node keeps what it has when it runs alone: its name, parameters, topics, QoS and /diagnostics; its
``--params-file`` applies by node name. The nodes share one rclpy context, and so one DDS participant (Fast
DDS then delivers between them inside the process), and one executor (AIC_EXECUTOR, the EventsExecutor by
default): a tick passed from node to node costs no process switch and no wake-up per process
(docs/composition.md for what was measured).

What is the process's and not a node's:
- ``sched_priority`` and ``cpu_affinity`` (Linux schedules threads): every node of a container must ask for
  the same, or the container refuses to start (aic_common.timing.scheduling.apply_node_scheduling).
- A failure. A node that cannot start (a bad parameter, a missing file) stops the container before it
  spins, exit status 1. A callback that raises stops the container whole, exit status 1, after rclpy has
  logged the exception with the node's name: its siblings go down with it, loudly, as a crashed process's
  nodes do. A node of ours whose callback failed half-way is in a state nobody tested; keeping its siblings
  running would hide the failure from the supervisor that restarts processes, while every node downstream
  of a dead one already falls back by itself (the MSC to T_bias on stale stiffness, the current controller
  on stale targets, the driver's watchdog on silence), as after a SIGKILL of the container.
"""

import sys
import traceback

from aic_common.node.composition import CompositionError, parse_container_arguments, resolve_component
from aic_common.node.spin import spin_nodes

FAILED = 1
"""Exit status of a container that stopped because a node failed to start or a callback raised."""


def _factory(spec):
    node_class = resolve_component(spec.component)
    return lambda: node_class(cli_args=spec.cli_args) if spec.cli_args else node_class()


def _callback_failed(error) -> int:
    print('component_container: a callback raised, so every node of this container stops (exit status '
          f'{FAILED}):\n{"".join(traceback.format_exception(error))}', file=sys.stderr, flush=True)
    return FAILED


def main(args=None) -> None:
    words = sys.argv[1:] if args is None else list(args)
    try:
        process_args, specs = parse_container_arguments(words)
        factories = [_factory(spec) for spec in specs]
    except CompositionError as error:
        print(f'component_container: {error}', file=sys.stderr)
        sys.exit(2)
    names = ', '.join(spec.component for spec in specs)
    print(f'component_container: starting {names}', flush=True)
    try:
        status = spin_nodes(factories, ['component_container', *process_args], drain=True,
                            on_error=_callback_failed)
    except Exception as error:      # noqa: BLE001  (a node's constructor refused to start)
        print(f'component_container: a node failed to start, so the container stops (exit status {FAILED}):\n'
              f'{"".join(traceback.format_exception(error))}', file=sys.stderr, flush=True)
        status = FAILED
    sys.exit(status)


if __name__ == '__main__':
    main()
