"""The committed muscle-length polynomial files (config/muscle_polynomials/) belong to the current robot
descriptions: a route edited without refitting would make every node that loads the file compute wrong
target lengths and Jacobians; the nodes refuse such a file, and so does this test before anyone runs it."""

import pytest
import yaml
from graph_runs import ROOT

from kengoro_description import load_description
from kengoro_description.muscle_polynomial import load_or_fit

FILES = sorted((ROOT / 'config' / 'muscle_polynomials').glob('*.yaml'))


def test_every_experiment_robot_has_a_polynomial_file():
    experiments = (ROOT / 'config' / 'experiments').glob('*.yaml')
    models = {yaml.safe_load(e.read_text())['robot_model'] for e in experiments}
    assert models == {'elbow', 'arm', 'body', 'myo_elbow'}
    assert models <= {f.stem for f in FILES}


@pytest.mark.parametrize('path', FILES, ids=lambda p: p.stem)
def test_polynomial_file_matches_its_description(path):
    description = load_description(path.stem)
    model = load_or_fit(description, str(path))
    assert model.muscle_names == description.muscle_names
