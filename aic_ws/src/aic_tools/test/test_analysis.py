"""Analysis on synthetic bags of the elbow experiment (no rclpy)."""

import json
import math
from pathlib import Path

import numpy as np
import pytest

from aic_tools.analysis import analyze_bag, run_analysis, summary_table, tension_metrics
from aic_tools.bag import read_bag
from aic_tools.experiment import load_experiment

from synthetic import REST_OFFSET_DEG, TICK, write_synthetic_bag

ELBOW = Path(__file__).resolve().parents[4] / 'config' / 'experiments' / 'elbow.yaml'


@pytest.fixture(scope='module')
def experiment():
    return load_experiment(ELBOW)


def test_bag_reader_series(tmp_path, experiment):
    path = tmp_path / 'jaic.mcap'
    write_synthetic_bag(path, experiment)
    bag = read_bag(path)
    states = bag['/muscle_states']
    assert states.names == ['triceps_brachii', 'brachialis', 'biceps_brachii']
    # The re-sent first tick is dropped: one row per stamp.
    assert len(states) == int(round(experiment.duration / TICK)) + 1
    assert states.column('tension', 'biceps_brachii')[0] == pytest.approx(8.0 * 9.80665)
    assert len(bag['/target_posture']) == len(experiment.targets())
    assert bag['/target_posture'].t[-1] == pytest.approx(experiment.phases()[-1].move_end)
    assert bag.end_time == pytest.approx(experiment.duration)


def test_metrics(tmp_path, experiment):
    path = tmp_path / 'jaic.mcap'
    write_synthetic_bag(path, experiment)
    result = analyze_bag(read_bag(path), experiment, 'jaic')
    assert result['complete']
    assert result['peak_tension_kgf'] == pytest.approx(35.0)
    assert result['peak_tension_muscle'] == 'triceps_brachii'
    assert result['peak_tension_time'] == pytest.approx(5.0)
    # min(triceps, brachialis + biceps) = min(35, 13) during the spike, min(10, 13) otherwise.
    assert result['peak_cocontraction_kgf'] == pytest.approx(13.0)
    assert result['time_above_threshold_s'] == pytest.approx(0.5, abs=1e-9)
    assert result['time_above_threshold_per_muscle_s']['biceps_brachii'] == 0.0
    errors = [e['error_deg']['elbow_pitch'] for e in result['tracking_error']]
    assert errors == pytest.approx(REST_OFFSET_DEG, abs=1e-6)
    assert result['max_final_tracking_error_deg'] == pytest.approx(1.5, abs=1e-6)
    assert result['jaic_roles']['kept'] is True
    assert result['jaic_roles']['fraction_expected_sign'] == {
        'brachialis': 1.0, 'biceps_brachii': 1.0, 'triceps_brachii': 1.0}


def test_role_violation_detected(tmp_path, experiment):
    path = tmp_path / 'jaic.mcap'
    wrong = write_synthetic_bag(path, experiment, wrong_triceps_sign_ticks=10)
    roles = analyze_bag(read_bag(path), experiment, 'jaic')['jaic_roles']
    assert wrong == 10
    assert roles['kept'] is False
    assert roles['fraction_expected_sign']['triceps_brachii'] == pytest.approx(1 - 10 / roles['moving_ticks'])
    assert roles['fraction_expected_sign']['biceps_brachii'] == 1.0


def test_cocontraction_definition():
    t = np.array([0.0, 1.0, 2.0])
    tension = np.array([[20.0, 5.0, 5.0], [5.0, 30.0, 30.0], [12.0, 6.0, 7.0]]) * 9.80665
    r = tension_metrics(t, ['tri', 'bra', 'bic'], tension,
                        {'side_a': ['tri'], 'side_b': ['bra', 'bic']}, heat_threshold_kgf=25.0)
    assert r['peak_cocontraction_kgf'] == pytest.approx(12.0)
    assert r['peak_cocontraction_time'] == 2.0
    assert r['peak_tension_muscle'] == 'bra'
    assert r['time_above_threshold_s'] == pytest.approx(1.0)


def test_run_analysis_writes_summary_and_figure(tmp_path, experiment):
    write_synthetic_bag(tmp_path / 'jaic.mcap', experiment)
    write_synthetic_bag(tmp_path / 'msc.mcap', experiment, wrong_triceps_sign_ticks=5)
    summary = run_analysis(experiment, tmp_path)
    assert set(summary['controllers']) == {'jaic', 'msc'}
    assert 'jaic_roles' not in summary['controllers']['msc']
    data = json.loads((tmp_path / 'summary.json').read_text())
    assert data['controllers']['jaic']['peak_tension_kgf'] == pytest.approx(35.0)
    markdown = (tmp_path / 'summary.md').read_text()
    assert '| JAIC | 35.0 | triceps_brachii | 13.0 | 0.50 | 0.50 / -1.00 / 1.50 | yes |' in markdown
    assert summary_table(summary) in markdown
    png = (tmp_path / 'elbow.png').read_bytes()
    assert png[:8] == b'\x89PNG\r\n\x1a\n' and len(png) > 20000
