"""The committed model-error report of myo_elbow is the generator's output, character for character."""

from pathlib import Path

from aic_analysis.model_error_doc import report
from kengoro_description import load_description
from kengoro_description.muscle_polynomial import MusclePolynomialModel


def test_model_error_doc_is_the_generated_report():
    """docs/myo_elbow_model.md is model_error_doc's output for the committed model and polynomial file."""
    root = Path(__file__).resolve().parents[4]
    polynomials = MusclePolynomialModel.load(str(root / 'config' / 'muscle_polynomials' / 'myo_elbow.yaml'))
    expected = report(load_description('myo_elbow'), polynomials, (0, 30, 60, 90))
    assert (root / 'docs' / 'myo_elbow_model.md').read_text() == expected
