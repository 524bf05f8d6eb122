"""Composition for rclpy: several nodes of the graph in one process, as ROS 2's rclcpp_components does for
C++ nodes. No rclpy here: the command line of a container and where its nodes' classes come from.

A node class that can be composed takes rclpy.node.Node's keyword arguments (``cli_args`` among them) and
passes them on, as every node of the graph does (aic_common.node.robot_node). It is found by name in the
``aic_common.components`` entry points that the packages' setup.py declare, one per executable and under the
executable's name (``joint_angle_ekf = aic_estimator.joint_angle_ekf_node:JointAngleEkfNode``), or given as
``package.module:Class`` (a user's own controller, no registration needed).

A container's command line (``component_container``; every ``--ros-args`` block is rcl's own syntax):

    component_container [--ros-args ARGS [--]] --node COMPONENT [--ros-args ARGS [--]] [--node ...]

The ``--ros-args`` before the first ``--node`` are the process's (rclpy.init: they apply to every node, as
``--ros-args`` of a single node's executable do, e.g. ``--log-level``); those after a ``--node`` are that
node's alone (``cli_args``): its ``--params-file`` (applied by node name, as for the node alone),
``-p name:=value``, ``-r __node:=other_name`` and remappings.
"""

from dataclasses import dataclass, field
from importlib import import_module
from importlib.metadata import entry_points

ENTRY_POINT_GROUP = 'aic_common.components'
"""The entry-point group in which a package registers its composable node classes."""


class CompositionError(ValueError):
    """A container's command line or one of its components is wrong."""


@dataclass
class ComponentSpec:
    """One node of a container: ``component`` (a registered name or ``package.module:Class``) and its own
    ``cli_args`` (``['--ros-args', ...]`` or [])."""
    component: str
    cli_args: list = field(default_factory=list)


def _ros_args_block(words: list, start: int) -> tuple:
    """The ``--ros-args`` block at ``words[start]`` (up to and without its closing ``--``, or to the next
    ``--node``, or to the end) and the index after it."""
    end = start + 1
    while end < len(words) and words[end] not in ('--', '--node'):
        end += 1
    block = words[start:end]
    return block, end + 1 if end < len(words) and words[end] == '--' else end


def parse_container_arguments(words: list) -> tuple:
    """Split a container's arguments (without the program name) into the process's rcl arguments (for
    rclpy.init) and one ComponentSpec per ``--node``, in order. Raises CompositionError on anything else."""
    process_args, specs, index = [], [], 0
    while index < len(words):
        word = words[index]
        if word == '--ros-args':
            block, index = _ros_args_block(words, index)
            if specs:
                specs[-1].cli_args += block if not specs[-1].cli_args else block[1:]
            else:
                process_args += block if not process_args else block[1:]
        elif word == '--node':
            if index + 1 >= len(words) or words[index + 1].startswith('--'):
                raise CompositionError('--node needs a component: a registered name or package.module:Class')
            specs.append(ComponentSpec(words[index + 1]))
            index += 2
        else:
            raise CompositionError(f"unexpected argument {word!r}: expected --node COMPONENT or --ros-args")
    if not specs:
        raise CompositionError('no --node given: a container needs at least one node')
    return process_args, specs


def registered_components() -> dict:
    """Registered name -> entry point, of every installed package's ``aic_common.components``."""
    return {point.name: point for point in entry_points(group=ENTRY_POINT_GROUP)}


def resolve_component(component: str, registry: dict = None):
    """The node class named ``component``: a registered name, or ``package.module:Class``."""
    if ':' in component:
        module_name, _, class_name = component.partition(':')
        try:
            return getattr(import_module(module_name), class_name)
        except (ImportError, AttributeError) as error:
            raise CompositionError(f'component {component!r}: {error}') from error
    registry = registered_components() if registry is None else registry
    if component not in registry:
        raise CompositionError(f"component {component!r} is not registered (registered: "
                               f"{', '.join(sorted(registry)) or 'none'}); give package.module:Class for one "
                               'that is not')
    return registry[component].load()
