"""Parameters as data, in the manner of generate_parameter_library: each node module has one table
(``PARAMETERS``, a tuple of ``ParameterSpec``) of the parameters its constructor declares, in the order it
declares them, and ``SHARED_PARAMETERS``, those the base classes and helpers declare for it
(``aic_common.node.robot_node``: ``robot_model``, ``sched_priority``, ``cpu_affinity``, ``lockstep``,
``polynomial_file``, ``model_update_period``). ``aic_common.node.declaration.declare_parameters`` declares a
table on a node through ``declare`` (descriptors, ranges, choices, read-only, the integer-for-double and
number-for-string overrides) and returns the values; ``parameter_reference`` (aic_experiments) writes
docs/parameters.md from the tables.

No rclpy here: the tables can be read (by the reference generator, by a test) without a ROS context.
"""

from dataclasses import dataclass


@dataclass(frozen=True)
class FromDescription:
    """A default or range bound a node takes from its robot description at start-up, not a number of the
    table: ``path`` is the attribute path in ``kengoro_description.RobotDescription``
    (``'module.tension_limit'``), ``kind`` the Python type of the value (for the reference)."""
    path: str
    kind: type = float

    def resolve(self, description):
        """The value in ``description`` (a RobotDescription)."""
        value = description
        for part in self.path.split('.'):
            value = getattr(value, part)
        return value

    def __str__(self) -> str:
        return self.path


@dataclass(frozen=True)
class ParameterSpec:
    """One parameter of a node: its ``name``, ``default`` (its type is the parameter's type; a
    ``FromDescription`` for a default the robot description gives), the ``description`` the node declares,
    its ``unit`` (for the reference only; the declared description says it in words), the range
    [``lower``, ``upper``] of a number (None: no range; either may be a ``FromDescription``), whether it is
    ``read_only`` (set at start-up only) and the allowed values (``choices``) of a string."""
    name: str
    default: object
    description: str
    unit: str = ''
    lower: object = None
    upper: object = None
    read_only: bool = False
    choices: object = None

    @property
    def kind(self) -> type:
        """The Python type of the value (bool, int, float, str, list)."""
        return self.default.kind if isinstance(self.default, FromDescription) else type(self.default)

    @property
    def type_name(self) -> str:
        """The ROS 2 parameter type: bool, integer, double, string, or '<element> array'."""
        names = {bool: 'bool', int: 'integer', float: 'double', str: 'string'}
        if self.kind in (list, tuple):
            elements = {type(value) for value in self.default} or {str}
            return f'{names[elements.pop()]} array' if len(elements) == 1 else 'array'
        return names[self.kind]

    def resolved(self, description=None) -> tuple:
        """(default, lower, upper) with every ``FromDescription`` taken from ``description``."""
        def value(entry):
            if not isinstance(entry, FromDescription):
                return entry
            if description is None:
                raise ValueError(f'parameter {self.name}: {entry.path} needs the robot description')
            return entry.resolve(description)
        return value(self.default), value(self.lower), value(self.upper)


def names(table) -> list:
    """The parameter names of a table, in order."""
    return [spec.name for spec in table]
