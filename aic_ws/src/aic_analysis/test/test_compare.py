"""compare_results on summaries written the way run_experiment writes them (no rclpy, no bags)."""

import json

import pytest

from aic_analysis.compare import comparison_table, load_summaries, main, sweep_series


def _summary(scale, jaic_peak, msc_peak, common=True):
    summary = {'experiment': 'arm_raise', 'robot_model': 'arm', 'duration': 19.5,
               'sim_parameters': {'model_error_scale': scale},
               'controllers': {'jaic': {'peak_tension_kgf': jaic_peak, 'peak_tension_muscle': 'pectoralis_major',
                                        'time_above_threshold_s': 2.26},
                               'msc': {'peak_tension_kgf': msc_peak, 'peak_tension_muscle': 'deltoid_middle',
                                       'time_above_threshold_s': 7.73}}}
    if common:
        summary['common_range'] = {'joint': 'shoulder_abduction', 'range_deg': [-3.0, 66.0],
                                   'peaks': {'jaic': {'kgf': 31.2, 'muscle': 'trapezius_upper', 'time': 6.6},
                                             'msc': {'kgf': jaic_peak, 'muscle': 'deltoid_middle', 'time': 6.3}}}
    return summary


@pytest.fixture()
def sweep(tmp_path):
    directories = []
    # Written out of order: the sweep sorts by the parameter, not by the order of the arguments.
    for scale, jaic, msc in ((1.0, 40.1, 37.9), (0.0, 19.8, 18.8), (0.5, 29.9, 30.0)):
        directory = tmp_path / f'arm_raise_error_{scale}'
        directory.mkdir()
        (directory / 'summary.json').write_text(json.dumps(_summary(scale, jaic, msc, common=scale != 0.0)))
        directories.append(directory)
    return directories


def test_table_has_a_row_per_run_and_controller(sweep):
    table = comparison_table(load_summaries(sweep)).splitlines()
    assert len(table) == 2 + 3 * 2
    assert table[2] == ('| arm_raise_error_1.0 | model_error_scale 1.0 | JAIC | 40.1 | pectoralis_major | 2.26 | '
                        '31.2 |')
    assert table[5].startswith('| arm_raise_error_0.0 | model_error_scale 0.0 | MSC | 18.8 |')
    assert table[5].endswith('| - |')       # no common range in that run


def test_sweep_series_is_sorted_by_the_parameter(sweep):
    series = sweep_series(load_summaries(sweep), 'model_error_scale')
    assert series == {'jaic': [(0.0, 19.8), (0.5, 29.9), (1.0, 40.1)],
                      'msc': [(0.0, 18.8), (0.5, 30.0), (1.0, 37.9)]}
    with pytest.raises(ValueError, match="ran without sim parameter 'sensor_seed'"):
        sweep_series(load_summaries(sweep), 'sensor_seed')


def test_command_line_writes_the_figure_and_names_a_missing_summary(sweep, tmp_path, capsys):
    figure = tmp_path / 'sweep.png'
    assert main([str(d) for d in sweep] + ['--plot', str(figure)]) == 0
    assert figure.stat().st_size > 10_000
    assert '| arm_raise_error_0.5 | model_error_scale 0.5 | MSC | 30.0 |' in capsys.readouterr().out
    assert main([str(sweep[0]), str(tmp_path / 'nothing')]) == 1
    assert 'nothing: no summary.json' in capsys.readouterr().err
