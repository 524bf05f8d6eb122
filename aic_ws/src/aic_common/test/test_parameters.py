"""aic_common.node.parameters: a table declared with ``declare_parameters`` gives the node what ``declare`` gives it
parameter by parameter (values, overrides, descriptors, ranges, choices), defaults and bounds from the
robot description included; the tables themselves need no rclpy."""

import subprocess
import sys
from types import SimpleNamespace

import pytest
import rclpy
from rclpy.exceptions import InvalidParameterValueException

from aic_common.node.declaration import LOCKSTEP, declare, declare_parameters, lockstep_parameter
from aic_common.node.parameters import FromDescription, ParameterSpec, names

TABLE = (
    ParameterSpec('rate', 500.0, 'a rate (Hz)', unit='Hz', lower=1.0, upper=1000.0, read_only=True),
    ParameterSpec('count', 3, 'a count', lower=0, upper=10, read_only=True),
    ParameterSpec('cpus', '', 'CPUs', read_only=True),
    ParameterSpec('mode', 'a', 'a mode', read_only=True, choices=('a', 'b')),
    ParameterSpec('on', True, 'a switch'),
    ParameterSpec('limit', FromDescription('module.tension_limit'), 'a limit (N)', unit='N', lower=0.0,
                  upper=FromDescription('module.load_cell_limit'), read_only=True),
)
DESCRIPTION = SimpleNamespace(module=SimpleNamespace(tension_limit=490.3, load_cell_limit=539.3))


def descriptors(node, names_):
    return [(node.get_parameter(name).value, node.describe_parameter(name)) for name in names_]


def on_a_node(arguments, declare_them):
    """What ``declare_them(node)`` returns and the values and descriptors of TABLE's parameters, on a node
    started with ``arguments`` after --ros-args."""
    context = rclpy.Context()
    rclpy.init(args=['--ros-args', *arguments], context=context)
    try:
        node = rclpy.create_node('parameters_test', context=context)
        try:
            return declare_them(node), descriptors(node, names(TABLE))
        finally:
            node.destroy_node()
    finally:
        rclpy.try_shutdown(context=context)


def one_by_one(node):
    """TABLE declared as the nodes did before the tables: one ``declare`` call per parameter."""
    values = {}
    for spec in TABLE:
        default, lower, upper = spec.resolved(DESCRIPTION)
        values[spec.name] = declare(node, spec.name, default, spec.description, lower, upper,
                                    read_only=spec.read_only, choices=spec.choices)
    return values


@pytest.mark.parametrize('arguments', [[], ['-p', 'rate:=250', '-p', 'cpus:=1', '-p', 'mode:=b', '-p', 'limit:=300']])
def test_a_table_declares_what_declare_does_one_by_one(arguments):
    values, declared = on_a_node(arguments, lambda node: declare_parameters(node, TABLE, DESCRIPTION))
    expected_values, expected = on_a_node(arguments, one_by_one)
    assert vars(values) == expected_values
    assert declared == expected
    assert [type(value) for value in vars(values).values()] == [float, int, str, str, bool, float]


def test_the_defaults_and_bounds_from_the_description():
    def on_a_robot_node(node):
        node.description = DESCRIPTION      # as a RobotNode has it
        return declare_parameters(node, TABLE)
    values, declared = on_a_node([], on_a_robot_node)
    assert values.limit == 490.3
    value, descriptor = declared[names(TABLE).index('limit')]
    assert value == 490.3 and descriptor.floating_point_range[0].to_value == 539.3
    assert TABLE[-1].resolved(DESCRIPTION) == (490.3, 0.0, 539.3)
    with pytest.raises(ValueError, match='needs the robot description'):
        TABLE[-1].resolved(None)


def test_a_value_outside_the_range_or_the_choices_stops_the_node():
    with pytest.raises(InvalidParameterValueException):
        on_a_node(['-p', 'rate:=5000'], lambda node: declare_parameters(node, TABLE, DESCRIPTION))
    with pytest.raises(ValueError, match='must be one of'):
        on_a_node(['-p', 'mode:=c'], lambda node: declare_parameters(node, TABLE, DESCRIPTION))


def test_types_and_the_lockstep_parameter():
    assert [spec.type_name for spec in TABLE] == ['double', 'integer', 'string', 'string', 'bool', 'double']
    assert ParameterSpec('topics', ['/a'], '').type_name == 'string array'
    spec = lockstep_parameter('chooses the QoS')
    assert spec.description == 'true: lockstep run (chooses the QoS); false: real time.'
    assert (spec.name, spec.default, spec.read_only) == (LOCKSTEP.name, LOCKSTEP.default, True)


def test_the_table_type_needs_no_rclpy():
    code = 'import sys, aic_common.node.parameters; assert "rclpy" not in sys.modules'
    subprocess.run([sys.executable, '-c', code], check=True)
