"""The house's floors (docs/architecture.md, "The packages and their imports"): every module of a package imports
only packages on a lower floor, and inside aic_common every part only lower parts. Read from the sources'
import statements (ast), the lazy ones inside functions included, so nothing runs."""

import ast
from pathlib import Path

import pytest
from graph_runs import ROOT

SRC = ROOT / 'aic_ws' / 'src'

FLOORS = {
    'kengoro_description': 1, 'aic_bags': 1, 'aic_interfaces': 1,
    'aic_common': 2,
    'aic_estimator': 3, 'aic_controller': 3, 'aic_msc': 3, 'aic_tools': 3,
    'aic_analysis': 4,
    'aic_render': 5,
    'kengoro_sim': 6,
    'aic_experiments': 7,
}
"""The table of docs/architecture.md."""

COMMON_PARTS = {'constants': 1, 'stamps': 1, 'ros_domain': 1, 'testing': 1, 'timing': 2, 'checks': 2, 'wire': 3,
                'node': 4}
"""aic_common's parts and ground modules, by floor."""


def imported_modules(path: Path, src: Path = SRC) -> set:
    """Every absolute module name ``path`` (a module under ``src``) imports: relative imports resolved within
    its package, ``from . import x`` as the module ``x`` of that package."""
    package = path.relative_to(src).parts[1:-1]   # the module's own package, e.g. ('aic_common', 'node')
    names = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            names.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom) and not node.level:
            names.add(node.module)
        elif isinstance(node, ast.ImportFrom):
            base = '.'.join(package[:len(package) - node.level + 1])
            if node.module:
                names.add(f'{base}.{node.module}')
            else:
                names.update(f'{base}.{alias.name}' for alias in node.names)
    return names


def package_modules(package: str):
    return sorted((SRC / package / package).rglob('*.py'))


def test_the_table_names_every_package_of_the_workspace():
    packages = {path.parent.name for path in SRC.glob('*/package.xml')}
    assert packages == set(FLOORS)


@pytest.mark.parametrize('package', sorted(set(FLOORS) - {'aic_interfaces'}))
def test_a_package_imports_only_packages_on_lower_floors(package):
    upward = []
    for path in package_modules(package):
        for module in imported_modules(path):
            top = module.split('.')[0]
            if top in FLOORS and top != package and FLOORS[top] >= FLOORS[package]:
                upward.append(f'{path.relative_to(SRC)} imports {module} (floor {FLOORS[top]})')
    assert not upward, '\n'.join(upward)


def test_aic_commons_parts_import_only_lower_parts():
    upward = []
    for path in package_modules('aic_common'):
        relative = path.relative_to(SRC / 'aic_common' / 'aic_common').parts
        own = relative[0].removesuffix('.py')
        if own == '__init__':
            continue
        for module in imported_modules(path):
            parts = module.split('.')
            if parts[0] != 'aic_common' or len(parts) < 2:
                continue
            other = parts[1]
            if other != own and COMMON_PARTS[other] >= COMMON_PARTS[own]:
                upward.append(f'{path.relative_to(SRC)} imports {module}')
    assert not upward, '\n'.join(upward)


def test_the_check_sees_an_upward_import(tmp_path):
    """The reader finds imports inside functions and relative ones: a lazy import of aic_experiments from a
    floor-3 module is seen."""
    module = tmp_path / 'aic_msc' / 'aic_msc' / 'probe.py'
    module.parent.mkdir(parents=True)
    module.write_text('from . import current_law\nfrom .stiffness_law import target_tensions\n\n\ndef f():\n'
                      '    from aic_experiments.bench import run\n    return run\n')
    assert imported_modules(module, tmp_path) == {'aic_msc.current_law', 'aic_msc.stiffness_law',
                                                  'aic_experiments.bench'}
