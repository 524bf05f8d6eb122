"""fit_muscle_polynomials writes a loadable file and prints the error table in mm."""

import numpy as np

from aic_controller.fit_muscle_polynomials import main
from kengoro_description import GeometricModel, MusclePolynomialModel, load_description


def test_fit_tool_writes_yaml(tmp_path, capsys):
    path = tmp_path / 'elbow.yaml'
    assert main(['--model', 'elbow', '--degree', '4', '--samples', '500', '--output', str(path)]) == 0
    printed = capsys.readouterr().out
    assert 'rms [mm]' in printed and 'biceps_brachii' in printed
    model = MusclePolynomialModel.load(path)
    description = load_description('elbow')
    model.check_matches(description)
    q = np.array([-1.2])
    np.testing.assert_allclose(model.lengths(q), GeometricModel(description).muscle_lengths(q), atol=3e-4)
    rms_mm = float(printed.split('biceps_brachii')[1].split()[1])
    assert abs(rms_mm - model.fit_report['biceps_brachii']['rms'] * 1e3) < 1e-3
