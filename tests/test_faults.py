"""Crash a controller process in a real-time run and restart it (aic_experiments run_faults, the same scenarios
as `make faults`, shortened): nothing else dies, the muscles end at T_bias with taut wires while the process
is gone, and the graph takes control again after the restart.

- The current controller (alone in its process, launch_graph's separate layout): nobody commands the driver
  any more, so its watchdog puts every module in the firmware's safe hold (status SAFE_HOLD) at T_bias.
- The MSC (alone): the current controller's targets go stale, so it regulates every muscle to T_bias itself
  (no driver safe hold).
- The container of the composed layout (every controller in one process): every controller dies at once and
  only the sim runs on; as with the current controller, the driver's watchdog puts every module in safe hold
  at T_bias, and the restarted container takes control again."""

import json
import subprocess
import warnings

from graph_runs import ROOT

RUN_FAULTS = ROOT / 'aic_ws/install/aic_experiments/lib/aic_experiments/run_faults'
STALLED_SIM_RATE_HZ = 100.0
"""Below this many of its 250 ticks/s over the outage, the sim stalled (below)."""


def run_scenarios(output):
    # The default scheduler, not run_faults --sched-priority: at SCHED_FIFO this graph and its runner took
    # 150-200 % of this 2-core machine's CPU (ps, 2026-12-19), so on a slower machine, or where a graph
    # outlives its run, every other test would get the 5 % that real-time throttling leaves; CI stop 23
    # hung at this test. FIFO fault runs are `make faults`'s to do (docs/notebook.md, "The stall after a
    # SIGKILL", with the 20 runs at priority 50).
    command = [str(RUN_FAULTS), '--scenarios', 'motor_current_controller', 'muscle_stiffness_controller',
               'controllers', '--control-rate', '250', '--settle', '3', '--outage', '4', '--recover', '6',
               '--output', str(output)]
    # About 30 s a scenario here (start-up, settle, outage, a restart of 3-8 s, recover, stop); 120 s each.
    result = subprocess.run(command, cwd=ROOT, capture_output=True, text=True, timeout=360)
    assert result.returncode == 0, result.stdout[-3000:] + result.stderr[-3000:]
    return result, {s['killed']: s for s in json.loads((output / 'faults.json').read_text())['scenarios']}


def test_killed_nodes_fall_back_to_t_bias_and_recover(tmp_path):
    # A 4 s outage. At the default scheduler, on a machine busy with other work, the sim and this runner went
    # without CPU for up to a second at a time, before the kill as much as after it (the runner then saw 3-90
    # states a second of 250; docs/notebook.md, "The stall after a SIGKILL"). Such a run is reported as a
    # warning and run once more; every assertion below applies to the run kept, and a second stall fails
    # the test.
    result, scenarios = run_scenarios(tmp_path / 'first')
    stalled = {k: (round(s['sim_rate_hz'], 1), s['sim_speed']) for k, s in scenarios.items()
               if s['sim_rate_hz'] <= STALLED_SIM_RATE_HZ}
    if stalled:
        # sim_speed (sim s per wall s, from the stamps) tells the sim's own stall from a runner that missed
        # the states it sent.
        warnings.warn(f'the graph stalled after the SIGKILL (states received per s over the outage, sim speed: '
                      f'{stalled}); running the scenarios once more')
        result, scenarios = run_scenarios(tmp_path / 'second')
    assert set(scenarios) == {'motor_current_controller', 'muscle_stiffness_controller', 'controllers'}
    for killed, scenario in scenarios.items():
        report = f'{killed}: {scenario}'
        # The nodes alone, the container with every controller in it (launch_graph's layouts).
        assert scenario['layout'] == ('composed' if killed == 'controllers' else 'separate'), report
        # Every other process (for the container: the sim) still runs, and so does the restarted one.
        assert scenario['others_alive'] and scenario['restarted_alive'], report
        assert scenario['sim_rate_hz'] > STALLED_SIM_RATE_HZ, report          # the sim kept publishing
        assert scenario['safe_tension_after_s'] is not None, report           # every module reached T_bias
        for tension in scenario['tension_end_of_outage_kgf']:
            assert abs(tension - 2.0) < 0.3, report                          # ... and stayed there, taut
        assert scenario['angle_before_kill_deg'] < -35.0, report              # held near -45 deg before
        # Limp: the forearm fell towards hanging (how far depends on how much sim time the outage took).
        assert scenario['angle_end_of_outage_deg'] > scenario['angle_before_kill_deg'] + 10.0, report
        assert scenario['output_back_s'] is not None, report                  # the restarted node publishes
        assert scenario['restart_attempts'] <= 3, report
        assert scenario['posture_back_s'] is not None, report                 # and the elbow is lifted back
    # Nobody commands the driver, whether the current controller died alone or with every other controller.
    assert scenarios['motor_current_controller']['driver_safe_hold'] is True
    assert scenarios['controllers']['driver_safe_hold'] is True
    # With the MSC killed the current controller holds T_bias itself, and the driver's safe hold is not
    # needed; it is not asserted off: in one run of five the sim stalled for 1 s right after the SIGKILL
    # (its watchdog then saw a 1 s old command and tripped, the fail-safe answer to a stall; docs/notebook.md).
    assert '| motor_current_controller | jaic | yes |' in result.stdout
    assert '| controllers | jaic | yes |' in result.stdout
