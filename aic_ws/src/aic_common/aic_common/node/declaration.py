"""Declaration of one parameter on a node, with its descriptor (range, allowed values, read-only) and the
command line's number overrides read as the parameter's type; the ``lockstep`` parameter every node has."""

import dataclasses
from types import SimpleNamespace

from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor
from rclpy.parameter import Parameter

from aic_common.constants import LOCKSTEP_DEFAULT
from aic_common.node.parameters import FromDescription, ParameterSpec


def _integer_override_as_double(node, name: str) -> None:
    """``-p control_rate:=500`` reaches rclpy as an integer, and rclpy refuses an integer for a double
    parameter at declaration (InvalidParameterTypeException); the same number is meant, so the override
    becomes the double before the declaration. rclpy keeps the overrides in ``Node._parameter_overrides``
    (the one place it reads them from when declaring)."""
    overrides = getattr(node, '_parameter_overrides', {})
    override = overrides.get(name)
    if override is not None and override.type_ == Parameter.Type.INTEGER:
        overrides[name] = Parameter(name, Parameter.Type.DOUBLE, float(override.value))


def _number_override_as_string(node, name: str) -> None:
    """``-p cpu_affinity:=1`` reaches rclpy as an integer (the command line's YAML reads a bare number so),
    and rclpy refuses it for a string parameter; the text typed is meant, so the override becomes that
    string before the declaration."""
    overrides = getattr(node, '_parameter_overrides', {})
    override = overrides.get(name)
    if override is not None and override.type_ in (Parameter.Type.INTEGER, Parameter.Type.DOUBLE):
        overrides[name] = Parameter(name, Parameter.Type.STRING, str(override.value))


def declare(node, name: str, default, description: str, lower=None, upper=None, read_only=False,
            choices=None):
    """Declare one parameter with a descriptor (range for numbers, allowed values in the description for
    choices) and return its value. A value outside the range fails at start-up, as rclpy enforces it."""
    descriptor = ParameterDescriptor(description=description, read_only=read_only)
    if choices is not None:
        descriptor.additional_constraints = 'one of: ' + ', '.join(map(str, choices))
    if isinstance(default, bool):
        pass
    elif isinstance(default, int) and (lower is not None or upper is not None):
        descriptor.integer_range = [IntegerRange(from_value=int(lower), to_value=int(upper), step=1)]
    elif isinstance(default, float) and (lower is not None or upper is not None):
        descriptor.floating_point_range = [FloatingPointRange(from_value=float(lower), to_value=float(upper),
                                                              step=0.0)]
    if isinstance(default, float):
        _integer_override_as_double(node, name)
    elif isinstance(default, str):
        _number_override_as_string(node, name)
    value = node.declare_parameter(name, default, descriptor).value
    if choices is not None and value not in choices:
        raise ValueError(f'parameter {name}={value!r} must be one of {choices}')
    return value



def declare_parameters(node, table, description=None) -> SimpleNamespace:
    """Declare every parameter of ``table`` on ``node``, in order, with ``declare``,
    and return their values as attributes (``values.kp``). A ``FromDescription`` default or bound is taken
    from ``description``, by default the node's own (``node.description``, a RobotNode's)."""
    values = {}
    for spec in table:
        if description is None and any(isinstance(entry, FromDescription)
                                       for entry in (spec.default, spec.lower, spec.upper)):
            description = node.description
        default, lower, upper = spec.resolved(description)
        values[spec.name] = declare(node, spec.name, default, spec.description, lower, upper,
                                    read_only=spec.read_only, choices=spec.choices)
    return SimpleNamespace(**values)


LOCKSTEP = ParameterSpec('lockstep', LOCKSTEP_DEFAULT, 'true: lockstep run ({effect}); false: real time.',
                         read_only=True)
"""The ``lockstep`` parameter every node has, with the one default (aic_common.constants.LOCKSTEP_DEFAULT),
read-only. ``{effect}`` in its description is what it changes in the node (``lockstep_parameter``)."""


def lockstep_parameter(effect: str) -> ParameterSpec:
    """``LOCKSTEP`` for a node in which lockstep does ``effect``."""
    return dataclasses.replace(LOCKSTEP, description=LOCKSTEP.description.format(effect=effect))


def declare_lockstep(node, what: str) -> bool:
    """Declare the ``lockstep`` parameter every node has (``LOCKSTEP``); ``what`` says what it changes in
    this node."""
    return declare_parameters(node, (lockstep_parameter(what),)).lockstep
