"""Analysis on synthetic bags of the elbow experiment (no rclpy)."""

import json
import math
import warnings
from pathlib import Path

import numpy as np
import pytest
from synthetic import REST_OFFSET_DEG, TICK, write_synthetic_bag

from aic_analysis.cli import run_analysis
from aic_analysis.experiment import load_experiment
from aic_analysis.metrics import analyze_bag, pose_holding, temperature_metrics, tension_metrics
from aic_analysis.reports import summary_table
from aic_bags.reader import read_bag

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
    # Every step of elbow.yaml flexes: the geometric model makes the flexors agonists and the triceps the
    # antagonist, which is the synthetic s on every tick.
    assert [step['role_share'] for step in result['steps']] == [
        {'brachialis': 1.0, 'biceps_brachii': 1.0, 'triceps_brachii': 1.0}] * 3
    assert [step['final_error_deg'] for step in result['steps']] == pytest.approx(
        [abs(e) for e in REST_OFFSET_DEG], abs=1e-6)
    # The synthetic truth is the target plus a constant offset at rest: no oscillation.
    assert [step['rest_peak_to_peak_deg'] for step in result['steps']] == pytest.approx([0.0] * 3, abs=1e-9)
    # Overshoot: past the goal in the move's direction (flexion, negative): only the -1.0 deg rest offset.
    assert [step['overshoot_deg'] for step in result['steps']] == pytest.approx([0.0, 1.0, 0.0], abs=1e-6)
    # Co-contraction per step: min(triceps, 13); the 35 kgf spike at 5.0 s is in the first step's rest.
    assert [step['cocontraction_kgf'] for step in result['steps']] == pytest.approx([13.0, 10.0, 10.0])


def test_role_violation_detected(tmp_path, experiment):
    path = tmp_path / 'jaic.mcap'
    wrong = write_synthetic_bag(path, experiment, wrong_triceps_sign_ticks=10)
    steps = analyze_bag(read_bag(path), experiment, 'jaic')['steps']
    assert wrong == 10
    first = experiment.phases()[0]
    judged = round((first.move_end - first.move_start - 0.1) / TICK)   # after role_check_margin
    assert steps[0]['role_share']['triceps_brachii'] == pytest.approx(1 - 10 / judged, abs=1e-3)
    assert steps[0]['role_share']['biceps_brachii'] == 1.0
    assert steps[1]['role_share']['triceps_brachii'] == 1.0


def test_roles_follow_the_direction_of_each_move(tmp_path):
    """An extension after a flexion: the synthetic s (flexors agonists throughout) has the paper's role on
    every tick of the flexion and on none of the extension, where the triceps is the agonist."""
    text = ELBOW.read_text().replace('    - {elbow_pitch: -60.0}\n    - {elbow_pitch: -90.0}\n',
                                     '    - {elbow_pitch: -60.0}\n    - {elbow_pitch: -20.0}\n')
    assert '-20.0' in text
    (tmp_path / 'flex_extend.yaml').write_text(text)
    experiment = load_experiment(tmp_path / 'flex_extend.yaml')
    write_synthetic_bag(tmp_path / 'jaic.mcap', experiment)
    steps = analyze_bag(read_bag(tmp_path / 'jaic.mcap'), experiment, 'jaic')['steps']
    assert steps[1]['role_share'] == {'brachialis': 1.0, 'biceps_brachii': 1.0, 'triceps_brachii': 1.0}
    assert steps[2]['role_share'] == {'brachialis': 0.0, 'biceps_brachii': 0.0, 'triceps_brachii': 0.0}
    # MSC's s decides nothing: no roles.
    assert 'role_share' not in analyze_bag(read_bag(tmp_path / 'jaic.mcap'), experiment, 'msc')['steps'][0]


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
    assert all('role_share' not in step for step in summary['controllers']['msc']['steps'])
    data = json.loads((tmp_path / 'summary.json').read_text())
    assert data['controllers']['jaic']['peak_tension_kgf'] == pytest.approx(35.0)
    markdown = (tmp_path / 'summary.md').read_text()
    assert ('| JAIC | 35.0 | triceps_brachii | 13.0 | 0.50 | 0.00 | 0.50 / -1.00 / 1.50 | '
            '100 % (triceps_brachii, step 1) |') in markdown
    assert '| step 1 | JAIC | 100 % (triceps_brachii) | 13.0 | 0.50 | 0.00 |' in markdown
    assert summary_table(summary) in markdown
    png = (tmp_path / 'elbow.png').read_bytes()
    assert png[:8] == b'\x89PNG\r\n\x1a\n' and len(png) > 20000


def test_the_recorders_own_accounting_is_reported_beside_the_analysis_count(tmp_path, experiment):
    """The recorder's metadata record (its count while recording, its CPU share) reaches the summary and its
    recording table; a bag without one (an older recorder, another tool's) has none and no row."""
    record = {'lockstep': 'true', 'cpu_share': '0.0512', 'ticks /muscle_states': '1751',
              'missing /muscle_states': '0', 'ticks /muscle_stiffness': '1748', 'missing /muscle_stiffness': '3'}
    write_synthetic_bag(tmp_path / 'jaic.mcap', experiment, metadata={'aic_recorder': record})
    write_synthetic_bag(tmp_path / 'msc.mcap', experiment)
    summary = run_analysis(experiment, tmp_path)
    assert summary['controllers']['jaic']['recorder'] == {
        'lockstep': True, 'cpu_share': pytest.approx(0.0512),
        'topics': {'/muscle_states': {'ticks': 1751, 'missing': 0}, '/muscle_stiffness': {'ticks': 1748, 'missing': 3}}}
    assert summary['controllers']['msc']['recorder'] is None
    markdown = (tmp_path / 'summary.md').read_text()
    # The synthetic bag itself holds every tick: the analysis' own count finds none missing.
    assert '| JAIC | lockstep | 1751 | /muscle_stiffness 3 | none | 0.051 |' in markdown
    assert '| MSC | lockstep' not in markdown and '| MSC | real time' not in markdown


def test_time_at_the_load_cell_limit():
    # 55 kgf is where the load cell saturates: 0.5 s of triceps at the limit (two 0.25 s samples), one
    # sample of biceps just below it (not saturated).
    t = np.array([0.0, 0.25, 0.5, 0.75])
    tension = np.array([[10.0, 5.0], [55.0, 5.0], [55.0, 54.5], [10.0, 5.0]]) * 9.80665
    r = tension_metrics(t, ['tri', 'bic'], tension, heat_threshold_kgf=30.0, load_cell_limit_kgf=55.0)
    assert r['time_at_limit_s'] == pytest.approx(0.5)
    assert r['time_at_limit_per_muscle_s'] == {'tri': pytest.approx(0.5)}
    assert r['time_above_threshold_s'] == pytest.approx(0.5)
    assert 'time_at_limit_s' not in tension_metrics(t, ['tri', 'bic'], tension)


def test_estimation_error_against_ground_truth_at_the_estimate_stamp():
    from aic_analysis.metrics import estimation_errors
    truth_t = np.arange(0.0, 2.0, 0.002)
    truth = np.stack([np.sin(truth_t), np.zeros_like(truth_t)], axis=1)
    estimate_t = truth_t[::5]                       # the EKF skipped ticks: compare at its own stamps
    estimate = truth[::5].copy()
    estimate[:, 0] += np.radians(2.0)              # a 2 deg bias on the first joint
    estimate[estimate_t > 1.5, 1] = np.radians(-4.0)  # a late 4 deg error on the second
    estimate[estimate_t < 0.5, 1] = np.radians(30.0)  # before the settle time: not counted
    errors = estimation_errors(estimate_t, ['a', 'b'], estimate, truth_t, ['b', 'a'][::-1], truth, after=0.5)
    assert errors['a']['rms_deg'] == pytest.approx(2.0, abs=1e-9)
    assert errors['a']['max_deg'] == pytest.approx(2.0, abs=1e-9)
    assert errors['b']['max_deg'] == pytest.approx(4.0, abs=1e-9)
    late = np.sum(estimate_t > 1.5) / np.sum(estimate_t > 0.5)
    assert errors['b']['rms_deg'] == pytest.approx(4.0 * math.sqrt(late), rel=1e-9)


def test_all_muscle_figure_and_joint_table(tmp_path, experiment):
    from dataclasses import replace

    from aic_analysis.reports import joint_table
    write_synthetic_bag(tmp_path / 'jaic.mcap', experiment)
    write_synthetic_bag(tmp_path / 'msc.mcap', experiment)
    paper_layout = replace(experiment, analysis={**experiment.analysis, 'figure': 'all_muscles'})
    summary = run_analysis(paper_layout, tmp_path)
    figure = tmp_path / f'{experiment.name}.png'
    assert figure.stat().st_size > 20_000
    table = joint_table(summary)
    # One row per controller and joint, with the largest final error over the rests (1.5 deg here).
    assert '| JAIC | elbow_pitch | 1.50 |' in table and '| MSC | elbow_pitch | 1.50 |' in table
    assert table in (tmp_path / 'summary.md').read_text()


def _labelled_experiment():
    from aic_analysis.experiment import parse_experiment
    return parse_experiment({
        'name': 'd', 'robot_model': 'elbow', 'controllers': ['jaic'], 'settle_time': 1.0, 'target_period': 0.5,
        'motion': {'start': {'a': 0.0, 'b': 0.0}, 'move_time': 1.0, 'rest_time': 9.0, 'waypoints': [
            {'label': 'pull-up 1', 'posture': {'a': 30.0}},
            {'label': 'pose', 'posture': {'b': 20.0}}]}})


def test_temperature_heating_in_and_outside_the_exertion():
    """Heating is the rise within a labelled phase: the pull-up heats muscle m1 by 4 K; during the pose it
    cools and m2 rises by 0.5 K; m1 was derated and m2 tension-limited on one tick."""
    experiment = _labelled_experiment()
    t = np.arange(0.0, 21.0, 0.1)
    m1 = np.where(t < 1.0, 25.0, np.where(t < 11.0, 25.0 + 0.4 * (t - 1.0), 29.0 - 0.1 * (t - 11.0)))
    m2 = np.where(t < 11.0, 25.0, 25.0 + 0.05 * (t - 11.0))
    status = np.zeros((len(t), 2), dtype=int)
    status[50, 0], status[150, 1] = 4, 2
    result = temperature_metrics(t, ['m1', 'm2'], np.stack([m1, m2], axis=1), status, experiment, ['pull-up'])
    assert result['peak_temperature_c'] == pytest.approx(29.0, abs=0.05)
    assert result['peak_temperature_muscle'] == 'm1'
    assert result['heating_in_exertion_k'] == pytest.approx(4.0, abs=0.05)
    assert result['heating_in_exertion_where'] == 'm1 in pull-up 1'
    assert result['heating_outside_exertion_k'] == pytest.approx(0.5, abs=0.01)
    assert result['derated_muscles'] == ['m1'] and result['tension_limited_muscles'] == ['m2']


def test_a_muscle_missing_from_some_messages_reports_no_flag_there():
    """The bag's status arrays are float with NaN where a message did not carry the muscle: those ticks
    report no flag (NaN cast to an integer is whatever the platform makes of it, numpy warns), and the
    flags that were reported still count."""
    experiment = _labelled_experiment()
    t = np.arange(0.0, 21.0, 0.1)
    temperature = np.full((len(t), 2), 25.0)
    status = np.zeros((len(t), 2))
    status[:100, 1] = np.nan
    status[120, 0] = 4.0
    with warnings.catch_warnings():
        warnings.simplefilter('error')
        result = temperature_metrics(t, ['m1', 'm2'], temperature, status, experiment, ['pull-up'])
    assert result['derated_muscles'] == ['m1'] and result['tension_limited_muscles'] == []


def test_pose_held_judges_the_joints_the_waypoint_commands():
    experiment = _labelled_experiment()
    errors = [{'step': 1, 'time': 11.0, 'error_deg': {'a': -20.0, 'b': 1.0}},
              {'step': 2, 'time': 21.0, 'error_deg': {'a': -20.0, 'b': 3.0}}]
    poses = pose_holding(errors, experiment, 15.0)
    assert [(p['label'], p['held'], p['worst_joint']) for p in poses] == [('pull-up 1', False, 'a'),
                                                                        ('pose', True, 'b')]


def test_common_range_compares_the_peaks_over_the_range_every_controller_reached():
    """One controller raises the joint to 120 deg and meets 49 kgf at the top, 25 kgf below 52 deg; the
    other stalls at 52 deg with 43 kgf: over 0 .. 52 deg the first peaks at 25, the second at 43."""
    from aic_analysis.metrics import common_range_peaks
    from aic_analysis.reports import common_range_text
    t = np.linspace(0.0, 10.0, 1001)
    full = np.radians(120.0) * np.sin(np.pi * t / 10.0)
    stalled = np.radians(52.0) * np.sin(np.pi * t / 10.0)
    kgf = 9.80665

    def tensions(angle, peak_at_top, peak_below):
        low = np.where(np.degrees(angle) <= 52.0, peak_below * np.degrees(angle) / 52.0, 0.0)
        high = np.where(np.degrees(angle) > 52.0, peak_at_top * np.degrees(angle) / 120.0, 2.0)
        return np.stack([low, high], axis=1) * kgf

    runs = {'jaic': (t, full, t, ['m_low', 'm_high'], tensions(full, 49.0, 25.0)),
            'msc': (t, stalled, t, ['m_low', 'm_high'], tensions(stalled, 0.0, 43.0))}
    common = common_range_peaks(runs, 'shoulder_abduction')
    assert common['range_deg'] == pytest.approx([0.0, 52.0], abs=0.01)
    assert common['peaks']['jaic']['kgf'] == pytest.approx(25.0, abs=0.2)
    assert common['peaks']['jaic']['muscle'] == 'm_low'
    assert common['peaks']['msc']['kgf'] == pytest.approx(43.0, abs=0.1)
    assert common['peaks']['msc']['time'] == pytest.approx(5.0, abs=0.01)
    assert 'JAIC 24.9 kgf (m_low), MSC 43.0 kgf (m_low)' in common_range_text({'common_range': common})


def test_paper_line_says_whether_jaic_came_out_below_msc():
    from aic_analysis.reports import paper_text
    summary = {'paper_peak_kgf': {'msc': 55, 'aic': 45},
               'controllers': {'jaic': {'peak_tension_kgf': 40.1}, 'msc': {'peak_tension_kgf': 37.9}}}
    assert paper_text(summary) == ('Paper (Kengoro): peak tension MSC 55 kgf, AIC 45 kgf. Here: MSC 37.9 kgf, '
                                   'JAIC 40.1 kgf: not lower, unlike the paper.')
    summary['controllers']['jaic']['peak_tension_kgf'] = 30.2
    assert paper_text(summary).endswith('JAIC 30.2 kgf: lower, as in the paper.')
    del summary['controllers']['msc']
    assert paper_text(summary) == ''            # nothing to set JAIC against
    assert paper_text({'controllers': {'msc': {'peak_tension_kgf': 1.0}}}) == ''


def test_the_arm_experiments_carry_the_papers_peaks():
    config = ELBOW.parent
    assert {name: load_experiment(config / f'{name}.yaml').analysis['paper_peak_kgf']
            for name in ('shoulder', 'scapula', 'arm_raise')} == {
        'shoulder': {'msc': 43, 'aic': 28}, 'scapula': {'msc': 44, 'aic': 37}, 'arm_raise': {'msc': 55, 'aic': 45}}
