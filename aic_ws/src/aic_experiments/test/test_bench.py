"""The bench's report: bench.json keeps the layout other tools read, the table shows the ratio to the relay
chain and the missed-tick percentage, the plot is written (no graph run here; tests/test_bench_run.py runs
one)."""

import json

from aic_experiments.bench import bench_json, plot, summary_table

LOCKSTEP = [{'model': 'elbow', 'muscles': 3, 'hops': 5, 'ticks_per_s': 400.0, 'baseline_ticks_per_s': 800.0},
            {'model': 'arm', 'muscles': 18, 'hops': 5, 'ticks_per_s': 300.0, 'baseline_ticks_per_s': 750.0}]
REALTIME = [{'model': 'elbow', 'muscles': 3, 'rate_hz': 500.0, 'duration_s': 60.0, 'ticks': 30000,
             'missed_ticks': 30, 'latency_ms': {'p50': 1.2, 'p99': 2.5, 'max': 9.0}}]
COSTS = [{'node': 'joint_angle_ekf', 'muscles': 3, 'p50': 0.2, 'p99': 0.5},
         {'node': 'joint_angle_ekf', 'muscles': 18, 'p50': 0.4, 'p99': 0.9}]


def test_bench_json_has_the_layout_other_tools_read():
    bench = json.loads(json.dumps(bench_json('test machine', LOCKSTEP, REALTIME, COSTS)))
    assert list(bench) == ['machine', 'viewer', 'lockstep', 'realtime', 'node_cost_ms', 'latency_budget_ms']
    assert bench['viewer'] is False      # measured without the live viewer unless --viewer
    assert set(bench['lockstep'][0]) == {'model', 'muscles', 'hops', 'ticks_per_s', 'baseline_ticks_per_s'}
    assert set(bench['realtime'][0]) == {'model', 'muscles', 'rate_hz', 'duration_s', 'ticks', 'missed_ticks',
                                         'latency_ms'}
    assert set(bench['realtime'][0]['latency_ms']) == {'p50', 'p99', 'max'}
    assert set(bench['node_cost_ms'][0]) == {'node', 'muscles', 'p50', 'p99'}


def test_table_shows_the_ratio_and_the_missed_share(tmp_path):
    table = summary_table(bench_json('m', LOCKSTEP, REALTIME, COSTS))
    assert '| elbow | 3 | 5 | 400 | 800 | 0.50 |' in table
    assert '| arm | 18 | 5 | 300 | 750 | 0.40 |' in table
    assert '| elbow | 3 | 500 | 60 | 30000 | 30 | 0.10 | 1.20 / 2.50 / 9.0 |' in table   # of 30 000 due
    assert '| joint_angle_ekf | 18 | 0.400 | 0.900 |' in table
    budget = [{'model': 'elbow', 'muscles': 3, 'rate_hz': 500.0, 'topic': '/muscle_commands', 'ticks': 29000,
               'p50': 1.1, 'p99': 2.4}]
    assert '| elbow | 500 | /muscle_commands | 29000 | 1.10 | 2.40 |' in summary_table(
        bench_json('m', LOCKSTEP, REALTIME, COSTS, budget))
    plot(bench_json('m', LOCKSTEP, REALTIME, COSTS), tmp_path / 'bench.png')
    assert (tmp_path / 'bench.png').stat().st_size > 10_000
