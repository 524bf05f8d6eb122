"""``run_bench`` end to end on the elbow, short, in both layouts: the relay chains, the graph in lockstep and
in real time, and the node costs all reach bench.json with the layout other tools read. No speed is asserted
(a benchmark measures speed; tests do not)."""

import json
import os
import subprocess

from graph_runs import ROOT

TIMED = {'muscle_driver_sim', 'joint_angle_ekf', 'antagonist_inhibition', 'muscle_stiffness_controller',
         'motor_current_controller'}
LAYOUTS = ['composed', 'separate']
PROCESSES = {'composed': {'muscle_driver_sim', 'controllers'}, 'separate': TIMED}
"""The processes whose CPU each layout measures at least: composed, the controllers are one container."""


def test_bench_measures_every_part_on_the_elbow(tmp_path):
    run_bench = ROOT / 'aic_ws/install/aic_experiments/lib/aic_experiments/run_bench'
    result = subprocess.run([str(run_bench), '--models', 'elbow', '--output', str(tmp_path),
                             '--lockstep-seconds', '3', '--realtime-seconds', '3', '--warmup', '1',
                             '--baseline-ticks', '300', '--search-seconds', '3', '--search-rates', '500', '50'],
                            capture_output=True, text=True, timeout=600,
                            env=dict(os.environ, AIC_ROOT=str(ROOT)))
    assert result.returncode == 0, result.stdout[-2000:] + result.stderr[-2000:]
    bench = json.loads((tmp_path / 'bench.json').read_text())
    assert list(bench) == ['machine', 'viewer', 'lockstep', 'realtime', 'node_cost_ms', 'latency_budget_ms',
                           'rate_search', 'max_realtime_rate_hz', 'node_cpu_ms_per_tick', 'learning',
                           'node_tick_cpu_ms', 'overhead_ms_per_tick']
    assert bench['machine'] and bench['viewer'] is False and bench['learning'] is False
    assert [row['layout'] for row in bench['lockstep']] == LAYOUTS
    for lockstep in bench['lockstep']:
        assert lockstep['model'] == 'elbow' and lockstep['muscles'] == 3 and lockstep['hops'] == 5
        assert lockstep['ticks_per_s'] > 0 and lockstep['baseline_ticks_per_s'] > 0
        assert lockstep['raw_baseline_ticks_per_s'] > 0 and lockstep['composed_raw_baseline_ticks_per_s'] > 0
    assert [row['layout'] for row in bench['realtime']] == LAYOUTS
    for realtime in bench['realtime']:
        assert realtime['rate_hz'] == 500.0 and realtime['duration_s'] > 2.5
        # Every tick of the window is either run and answered, or counted missed; at most all of them are.
        assert realtime['ticks'] > 0
        assert 0 <= realtime['missed_ticks'] <= realtime['rate_hz'] * realtime['duration_s'] + 1
        latency = realtime['latency_ms']
        assert 0 < latency['p50'] <= latency['p99'] <= latency['max']
    for layout in LAYOUTS:
        assert {row['node'] for row in bench['node_cost_ms'] if row['layout'] == layout} == TIMED
        # Every stage of the tick after the sim's state reached the bench, stamp by stamp.
        assert {row['topic'] for row in bench['latency_budget_ms'] if row['layout'] == layout} == {
            '/estimated_joint_states', '/muscle_stiffness', '/muscle_tension_targets', '/muscle_commands'}
    assert all(row['ticks'] > 0 and 0 < row['p50'] <= row['p99'] for row in bench['latency_budget_ms'])
    assert all(0 < row['p50'] <= row['p99'] for row in bench['node_cost_ms'])
    # The search starts at 500 Hz; held, nothing above it is on this ladder; not held, it tries 50 Hz.
    best = []
    for layout in LAYOUTS:
        trials = [trial for trial in bench['rate_search'] if trial['layout'] == layout]
        assert trials[0]['rate_hz'] == 500.0 and [t['rate_hz'] for t in trials[1:]] in ([], [50.0])
        assert (len(trials) == 1) == trials[0]['held']
        held = [t['rate_hz'] for t in trials if t['held']]
        best.append({'model': 'elbow', 'muscles': 3, 'layout': layout, 'rate_hz': max(held) if held else None})
    assert bench['max_realtime_rate_hz'] == best
    # Every process's whole CPU time per tick, in both modes and layouts, under the name it was started as.
    for layout in LAYOUTS:
        for mode in ('lockstep', 'realtime 500 Hz'):
            cpu = {row['node']: row['cpu_ms_per_tick'] for row in bench['node_cpu_ms_per_tick']
                   if row['mode'] == mode and row['layout'] == layout}
            assert PROCESSES[layout] <= set(cpu), (layout, mode, cpu)
            assert all(cpu[name] > 0 for name in PROCESSES[layout]), (layout, mode, cpu)
    # Each timed node's update step and input callbacks per lockstep tick, from its /diagnostics, in both
    # layouts: the callbacks hold the update.
    for layout in LAYOUTS:
        rows = {row['node']: row for row in bench['node_tick_cpu_ms'] if row['layout'] == layout}
        assert set(rows) == TIMED, (layout, rows)
        assert all(0 < row['update_cpu_ms_per_tick'] <= row['callback_cpu_ms_per_tick'] for row in rows.values())
    # The composed controllers' cost beyond their update steps, against the composed chain.
    (overhead,) = bench['overhead_ms_per_tick']
    assert overhead['model'] == 'elbow' and overhead['chain_cpu_ms_per_tick'] >= 0
    assert overhead['container_cpu_ms_per_tick'] > overhead['update_ms_per_tick'] > 0
    table = (tmp_path / 'bench.md').read_text()
    assert (tmp_path / 'bench.png').exists() and all(f'| elbow | 3 | {layout} | 5 |' in table for layout in LAYOUTS)
