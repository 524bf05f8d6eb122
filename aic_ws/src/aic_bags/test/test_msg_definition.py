"""The schema text the writer stores: a type's .msg, then each type it depends on once, breadth first; and
the type names it is found by."""

import pytest

from aic_bags.msg_definition import SEPARATOR, field_types, full_definition, split_type_name

MESSAGES = {
    ('pkg', 'Outer'): 'Header header\nInner[] inners\nother_pkg/Leaf leaf\nuint8 FLAG=4\nstring<=8 label\n',
    ('pkg', 'Inner'): 'other_pkg/Leaf[3] leaves  # a comment\nfloat64 x\n',
    ('other_pkg', 'Leaf'): 'int32 value\n',
    ('std_msgs', 'Header'): 'builtin_interfaces/Time stamp\nstring frame_id\n',
    ('builtin_interfaces', 'Time'): 'int32 sec\nuint32 nanosec\n',
}


def test_type_names_with_or_without_msg():
    assert split_type_name('sensor_msgs/msg/JointState') == ('sensor_msgs', 'JointState')
    assert split_type_name('sensor_msgs/JointState') == ('sensor_msgs', 'JointState')
    with pytest.raises(ValueError):
        split_type_name('JointState')


def test_field_types_skip_primitives_and_constants_and_resolve_header():
    assert field_types(MESSAGES[('pkg', 'Outer')], 'pkg') == [
        ('std_msgs', 'Header'), ('pkg', 'Inner'), ('other_pkg', 'Leaf')]


def test_full_definition_appends_every_dependency_once_breadth_first():
    text = full_definition('pkg', 'Outer', lambda package, name: MESSAGES[(package, name)])
    blocks = text.split(SEPARATOR + '\n')
    assert blocks[0] == MESSAGES[('pkg', 'Outer')]
    assert [b.splitlines()[0] for b in blocks[1:]] == [
        'MSG: std_msgs/Header', 'MSG: pkg/Inner', 'MSG: other_pkg/Leaf', 'MSG: builtin_interfaces/Time']
    assert text.endswith('uint32 nanosec\n')


def test_the_definitions_come_from_the_ament_index():
    text = full_definition('aic_interfaces', 'MuscleState')
    assert 'uint8 STATUS_DERATED=4' in text and 'MSG: builtin_interfaces/Time' in text
