"""The bench's report: bench.json keeps the layout other tools read, every graph measurement per layout
(composed, separate) side by side, the table shows the ratio to the relay chains and the missed-tick
percentage, the plot is written (no graph run here; tests/test_bench_run.py runs one)."""

import json
import subprocess
import sys
import time

import pytest

from aic_experiments.bench import missed_between, rates_to_try
from aic_experiments.bench_cli import parse_options
from aic_experiments.bench_figure import plot
from aic_experiments.bench_results import bench_json, held
from aic_experiments.bench_tables import summary_table
from aic_experiments.processes import cpu_per_tick_ms, launched_processes, node_cpu_seconds

BASELINES = {'elbow': {'baseline_ticks_per_s': 800.0, 'raw_baseline_ticks_per_s': 1000.0,
                       'composed_raw_baseline_ticks_per_s': 2000.0, 'composed_raw_baseline_cpu_ms_per_tick': 0.25},
             'arm': {'baseline_ticks_per_s': 750.0, 'raw_baseline_ticks_per_s': 1200.0,
                     'composed_raw_baseline_ticks_per_s': 1500.0, 'composed_raw_baseline_cpu_ms_per_tick': 0.3}}
LOCKSTEP = [{'model': 'elbow', 'muscles': 3, 'layout': 'composed', 'hops': 5, 'ticks_per_s': 500.0,
             **BASELINES['elbow']},
            {'model': 'elbow', 'muscles': 3, 'layout': 'separate', 'hops': 5, 'ticks_per_s': 400.0,
             **BASELINES['elbow']},
            {'model': 'arm', 'muscles': 18, 'layout': 'separate', 'hops': 5, 'ticks_per_s': 300.0,
             **BASELINES['arm']}]
TRIALS = [{'model': 'elbow', 'muscles': 3, 'layout': 'composed', 'rate_hz': 500.0, 'duration_s': 60.0,
           'ticks': 30000, 'missed_ticks': 20, 'held': True},
          {'model': 'elbow', 'muscles': 3, 'layout': 'composed', 'rate_hz': 800.0, 'duration_s': 60.0,
           'ticks': 48000, 'missed_ticks': 40, 'held': True},
          {'model': 'elbow', 'muscles': 3, 'layout': 'composed', 'rate_hz': 1000.0, 'duration_s': 4.0,
           'ticks': 3900, 'missed_ticks': 70, 'held': False},
          {'model': 'elbow', 'muscles': 3, 'layout': 'separate', 'rate_hz': 500.0, 'duration_s': 60.0,
           'ticks': 30000, 'missed_ticks': 20, 'held': True},
          {'model': 'elbow', 'muscles': 3, 'layout': 'separate', 'rate_hz': 1000.0, 'duration_s': 4.0,
           'ticks': 3900, 'missed_ticks': 70, 'held': False},
          {'model': 'body', 'muscles': 116, 'layout': 'composed', 'rate_hz': 500.0, 'duration_s': 2.0,
           'ticks': 900, 'missed_ticks': 400, 'held': False}]
REALTIME = [{'model': 'elbow', 'muscles': 3, 'layout': 'composed', 'rate_hz': 500.0, 'duration_s': 60.0,
             'ticks': 30000, 'missed_ticks': 3, 'latency_ms': {'p50': 0.8, 'p99': 1.5, 'max': 4.0}},
            {'model': 'elbow', 'muscles': 3, 'layout': 'separate', 'rate_hz': 500.0, 'duration_s': 60.0,
             'ticks': 30000, 'missed_ticks': 30, 'latency_ms': {'p50': 1.2, 'p99': 2.5, 'max': 9.0}}]
COSTS = [{'node': 'joint_angle_ekf', 'muscles': 3, 'layout': 'composed', 'p50': 0.2, 'p99': 0.5},
         {'node': 'joint_angle_ekf', 'muscles': 3, 'layout': 'separate', 'p50': 0.25, 'p99': 0.6},
         {'node': 'joint_angle_ekf', 'muscles': 18, 'layout': 'separate', 'p50': 0.4, 'p99': 0.9}]
CPU = [{'model': 'elbow', 'muscles': 3, 'layout': 'composed', 'mode': 'lockstep', 'node': 'controllers',
        'cpu_ms_per_tick': 1.2},
       {'model': 'elbow', 'muscles': 3, 'layout': 'composed', 'mode': 'lockstep', 'node': 'muscle_driver_sim',
        'cpu_ms_per_tick': 0.5},
       {'model': 'elbow', 'muscles': 3, 'layout': 'separate', 'mode': 'lockstep', 'node': 'joint_angle_ekf',
        'cpu_ms_per_tick': 0.6},
       {'model': 'elbow', 'muscles': 3, 'layout': 'separate', 'mode': 'lockstep', 'node': 'muscle_driver_sim',
        'cpu_ms_per_tick': 0.5}]


def test_bench_json_has_the_layout_other_tools_read():
    bench = json.loads(json.dumps(bench_json('test machine', LOCKSTEP, REALTIME, COSTS, rate_search=TRIALS)))
    assert list(bench) == ['machine', 'viewer', 'lockstep', 'realtime', 'node_cost_ms', 'latency_budget_ms',
                           'rate_search', 'max_realtime_rate_hz', 'node_cpu_ms_per_tick', 'learning',
                           'node_tick_cpu_ms', 'overhead_ms_per_tick']
    assert bench['viewer'] is False      # measured without the live viewer unless --viewer
    assert bench['learning'] is False    # and without the learner unless --learn
    assert set(bench['lockstep'][0]) == {'model', 'muscles', 'layout', 'hops', 'ticks_per_s',
                                         'baseline_ticks_per_s', 'raw_baseline_ticks_per_s',
                                         'composed_raw_baseline_ticks_per_s',
                                         'composed_raw_baseline_cpu_ms_per_tick'}
    # Per model and layout, in the trials' order.
    assert bench['max_realtime_rate_hz'] == [
        {'model': 'elbow', 'muscles': 3, 'layout': 'composed', 'rate_hz': 800.0},
        {'model': 'elbow', 'muscles': 3, 'layout': 'separate', 'rate_hz': 500.0},
        {'model': 'body', 'muscles': 116, 'layout': 'composed', 'rate_hz': None}]
    assert set(bench['realtime'][0]) == {'model', 'muscles', 'layout', 'rate_hz', 'duration_s', 'ticks',
                                         'missed_ticks', 'latency_ms'}
    assert set(bench['realtime'][0]['latency_ms']) == {'p50', 'p99', 'max'}
    assert set(bench['node_cost_ms'][0]) == {'node', 'muscles', 'layout', 'p50', 'p99'}


def test_the_controllers_cost_beyond_their_update_steps_is_held_against_the_composed_chain():
    # The container's 1.2 ms per tick less the four controllers' update steps (0.2 + 0.1 + 0.05 + 0.15 =
    # 0.5 ms) leaves 0.7 ms, 2.8 times the composed chain's 0.25 ms. Only the composed layout has a container.
    updates = [{'model': 'elbow', 'muscles': 3, 'layout': 'composed', 'mode': 'lockstep', 'node': node,
                'update_cpu_ms_per_tick': update, 'callback_cpu_ms_per_tick': 2 * update,
                'beyond_update_ms_per_tick': update} for node, update in (
        ('muscle_driver_sim', 0.4), ('joint_angle_ekf', 0.2), ('antagonist_inhibition', 0.1),
        ('muscle_stiffness_controller', 0.05), ('motor_current_controller', 0.15))]
    bench = bench_json('m', LOCKSTEP, REALTIME, COSTS, node_cpu=CPU, node_tick_cpu=updates)
    [row] = bench['overhead_ms_per_tick']
    assert row['model'] == 'elbow' and row['muscles'] == 3
    assert row['update_ms_per_tick'] == pytest.approx(0.5)
    assert row['beyond_update_ms_per_tick'] == pytest.approx(0.7)
    assert row['ratio_to_chain'] == pytest.approx(2.8)
    assert '| elbow | 3 | 1.200 | 0.500 | 0.700 | 0.250 | 2.80 |' in summary_table(bench)


def test_table_shows_the_ratio_and_the_missed_share(tmp_path):
    table = summary_table(bench_json('m', LOCKSTEP, REALTIME, COSTS))
    # graph / typed, raw and composed raw chain
    assert '| elbow | 3 | composed | 5 | 500 | 800 | 1000 | 2000 | 0.62 | 0.50 | 0.25 |' in table
    assert '| elbow | 3 | separate | 5 | 400 | 800 | 1000 | 2000 | 0.50 | 0.40 | 0.20 |' in table
    assert '| arm | 18 | separate | 5 | 300 | 750 | 1200 | 1500 | 0.40 | 0.25 | 0.20 |' in table
    assert '| elbow | 3 | separate | 500 | 60 | 30000 | 30 | 0.10 | 1.20 / 2.50 / 9.0 |' in table   # of 30 000 due
    assert '| elbow | 3 | composed | 500 | 60 | 30000 | 3 | 0.01 | 0.80 / 1.50 / 4.0 |' in table
    assert '| joint_angle_ekf | 18 | separate | 0.400 | 0.900 |' in table
    budget = [{'model': 'elbow', 'muscles': 3, 'layout': 'composed', 'rate_hz': 500.0, 'topic': '/muscle_commands',
               'ticks': 29000, 'p50': 1.1, 'p99': 2.4}]
    assert '| elbow | composed | 500 | /muscle_commands | 29000 | 1.10 | 2.40 |' in summary_table(
        bench_json('m', LOCKSTEP, REALTIME, COSTS, budget))


def test_layouts_side_by_side_in_the_table_and_the_plot(tmp_path):
    bench = bench_json('m', LOCKSTEP, REALTIME, COSTS, rate_search=TRIALS, node_cpu=CPU)
    table = summary_table(bench)
    # First table: per model and layout, against the composed raw chain, the CPU of all processes per
    # lockstep tick, the real-time window and the highest rate held ('-': not measured).
    assert table.startswith('| model | muscles | layout | lockstep ticks/s | graph / composed raw chain |')
    assert '| elbow | 3 | composed | 500 | 0.25 | 1.700 | 0.01 at 500 Hz | 0.80 | 800 |' in table
    assert '| elbow | 3 | separate | 400 | 0.20 | 1.100 | 0.10 at 500 Hz | 1.20 | 500 |' in table
    assert '| arm | 18 | separate | 300 | 0.20 | - | - | - | - |' in table
    plot(bench, tmp_path / 'bench.png')
    assert (tmp_path / 'bench.png').stat().st_size > 10_000
    plot(bench_json('m', LOCKSTEP[1:], REALTIME[1:], COSTS[1:]), tmp_path / 'separate.png')   # one layout, no CPU
    assert (tmp_path / 'separate.png').stat().st_size > 10_000


def test_table_lists_the_search_and_the_highest_rate_held():
    table = summary_table(bench_json('m', LOCKSTEP, REALTIME, COSTS, rate_search=TRIALS))
    assert '| elbow | 3 | composed | 1000 | 4 | 3900 | 70 | no |' in table
    assert ('Highest rate held (under 0.1 % missed): elbow composed 800 Hz, elbow separate 500 Hz, '
            'body composed none') in table


def test_missed_ticks_count_the_ticks_the_sim_did_not_run():
    # 10 s at 500 Hz: 5000 due; the sim ran 4900 (100 not run at all) and counted 30 late among them.
    first = {'ticks': 1000, 'missed_ticks': 5}
    last = {'ticks': 5900, 'missed_ticks': 35}
    assert missed_between(first, last, 500.0, 10.0) == pytest.approx(130.0)
    # Ahead of the rate (statuses a little more than 10 s apart in ticks): no negative count.
    assert missed_between(first, {'ticks': 6010, 'missed_ticks': 5}, 500.0, 10.0) == 0.0


def test_a_rate_holds_under_a_tenth_of_a_percent_missed_over_the_whole_window():
    assert held({'elapsed_s': 60.0, 'missed_ticks': 29, 'gave_up': False}, 500.0)       # 30 000 due: 0.097 %
    assert not held({'elapsed_s': 60.0, 'missed_ticks': 30, 'gave_up': False}, 500.0)   # 0.1 %
    assert not held({'elapsed_s': 60.0, 'missed_ticks': 0, 'gave_up': True}, 500.0)


def test_search_goes_up_from_a_rate_that_held_and_down_from_one_that_did_not():
    ladder = (1000.0, 800.0, 500.0, 250.0, 100.0)
    assert rates_to_try(ladder, 500.0, held=True) == [800.0, 1000.0]
    assert rates_to_try(ladder, 500.0, held=False) == [250.0, 100.0]
    assert rates_to_try(ladder, 1000.0, held=True) == []


def test_cpu_per_tick_is_the_cpu_time_over_the_ticks_and_sums_per_window():
    before = {'muscle_driver_sim': 10.0, 'controllers': 4.0}
    after = {'muscle_driver_sim': 11.5, 'controllers': 4.6, 'late_node': 1.0}
    per_tick = cpu_per_tick_ms(before, after, 1000)          # 1.5 s and 0.6 s of CPU over 1000 ticks
    assert per_tick == pytest.approx({'muscle_driver_sim': 1.5, 'controllers': 0.6})
    rows = [{'model': 'body', 'muscles': 116, 'layout': 'composed', 'mode': 'lockstep', 'node': n,
             'cpu_ms_per_tick': c} for n, c in per_tick.items()]
    table = summary_table(bench_json('m', LOCKSTEP, REALTIME, COSTS, node_cpu=rows + CPU))
    assert '| body | composed | lockstep | muscle_driver_sim | 1.500 |' in table
    assert '| body | composed | lockstep | controllers | 0.600 |' in table
    assert '| body | composed | lockstep | all processes | 2.100 |' in table
    assert '| elbow | composed | lockstep | all processes | 1.700 |' in table
    assert '| elbow | separate | lockstep | all processes | 1.100 |' in table


def test_the_processes_are_named_as_the_launcher_started_them():
    log = ('launch_graph: log directory /tmp/x\n'
           'launch_graph: started muscle_driver_sim (pid 4100), log /tmp/x/muscle_driver_sim.log\n'
           '[INFO] a node started (pid 1) is no line of the launcher\'s\n'
           'launch_graph: started controllers (pid 4107), log /tmp/x/controllers.log: container of '
           'joint_angle_ekf antagonist_inhibition\n'
           'launch_graph: jaic graph of elbow in lockstep mode running; Ctrl-C to stop\n')
    assert launched_processes(log) == {4100: 'muscle_driver_sim', 4107: 'controllers'}


def test_node_cpu_seconds_reads_each_process_by_its_name(tmp_path):
    """A child that burns 0.3 s of CPU, read from /proc under the name given; a pid gone is left out."""
    child = subprocess.Popen([sys.executable, '-c', 'import time\nend = time.process_time() + 0.3\n'
                              'while time.process_time() < end:\n    pass\ntime.sleep(30)\n'])
    gone = subprocess.Popen(['true'])
    gone.wait()
    processes = {child.pid: 'busy_node', gone.pid: 'gone_node'}
    try:
        deadline = time.monotonic() + 20.0
        while node_cpu_seconds(processes).get('busy_node', 0.0) < 0.25 and time.monotonic() < deadline:
            time.sleep(0.1)
        found = node_cpu_seconds(processes)
        assert set(found) == {'busy_node'} and 0.25 <= found['busy_node'] < 5.0
    finally:
        child.kill()
        child.wait()


def test_layouts_default_to_both_and_either_can_be_benched_alone():
    assert parse_options(['run_bench']).layouts == ['composed', 'separate']
    assert parse_options(['run_bench', '--layouts', 'separate']).layouts == ['separate']
    assert parse_options(['run_bench', '--layouts', 'separate', 'composed']).layouts == ['separate', 'composed']
    assert parse_options(['run_bench', '--layout', 'composed']).layouts == ['composed']
    with pytest.raises(SystemExit):
        parse_options(['run_bench', '--layout', 'composed', '--layouts', 'separate'])
    with pytest.raises(SystemExit):
        parse_options(['run_bench', '--layouts', 'stacked'])
