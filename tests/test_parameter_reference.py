"""Parameters as data (aic_common.node.parameters): docs/parameters.md is parameter_reference's output for the
nodes' tables, and each node's tables are what it declares. Every node is started in the test's process
(elbow, no overrides) and must declare exactly its module's SHARED_PARAMETERS and PARAMETERS (besides rclpy's
own), its own in the table's order, each with the table's default, range, choices, read-only flag and
description."""

import importlib
from importlib.metadata import entry_points
from pathlib import Path

import pytest
import rclpy

from aic_common.node.composition import ENTRY_POINT_GROUP
from aic_common.node.parameters import names
from aic_experiments.parameter_reference import NODES, REGENERATE, reference

ROOT = Path(__file__).resolve().parents[1]
RCLPY_OWN = {'use_sim_time', 'start_type_description_service'}
"""Parameters rclpy declares on every node."""


def test_docs_parameters_md_is_the_generated_reference():
    committed = (ROOT / 'docs' / 'parameters.md').read_text()
    assert committed == reference(), (
        f'docs/parameters.md differs from the parameter tables: regenerate it from the repository root with '
        f'`{REGENERATE}`')


def test_every_composable_node_is_in_the_reference():
    """A node registered for composition (setup.py, aic_common.components) is one of NODES, under its class."""
    classes = dict(NODES)
    registered = {entry.name: entry.value for entry in entry_points(group=ENTRY_POINT_GROUP)}
    assert registered and {name: classes.get(name) for name in registered} == registered


def start(name: str, class_path: str):
    """The module and the node of ``class_path``, started with no parameter set in an initialised rclpy
    context."""
    module_name, class_name = class_path.split(':')
    module = importlib.import_module(module_name)
    node_class = getattr(module, class_name)
    rclpy.init(args=[])
    if name == 'send_posture':
        from aic_tools.posture import parse_posture_args
        return module, node_class(parse_posture_args(['elbow_pitch=0']))
    return module, node_class()


@pytest.mark.parametrize('name, class_path', NODES, ids=[name for name, _ in NODES])
def test_a_node_declares_its_tables(name, class_path, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)         # the recorder writes its default output, recording.mcap, here
    node = None
    try:
        module, node = start(name, class_path)
        tables = module.SHARED_PARAMETERS + module.PARAMETERS
        assert len(set(names(tables))) == len(tables), f'{name}: a parameter in two tables'
        declared = [parameter for parameter in node._parameters if parameter not in RCLPY_OWN]
        assert set(declared) == set(names(tables))
        own = set(names(module.PARAMETERS))
        assert [parameter for parameter in declared if parameter in own] == names(module.PARAMETERS)
        for spec in tables:
            default, lower, upper = spec.resolved(getattr(node, 'description', None))
            descriptor = node.describe_parameter(spec.name)
            assert node.get_parameter(spec.name).value == default, spec.name
            assert (descriptor.description, descriptor.read_only) == (spec.description, spec.read_only), spec.name
            ranges = [(r.from_value, r.to_value) for r in
                      list(descriptor.floating_point_range) + list(descriptor.integer_range)]
            assert ranges == ([] if lower is None and upper is None else [(lower, upper)]), spec.name
            assert descriptor.additional_constraints == (
                '' if spec.choices is None else 'one of: ' + ', '.join(map(str, spec.choices))), spec.name
    finally:
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()
