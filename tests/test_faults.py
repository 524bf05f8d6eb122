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
import os
import subprocess
import threading
import time

import numpy as np
from graph_runs import ROOT

from aic_common.timing.scheduling import process_cpu_seconds
from conftest import TEST_MARKER_VARIABLE, processes_marked

RUN_FAULTS = ROOT / 'aic_ws/install/aic_experiments/lib/aic_experiments/run_faults'
STALLED_SIM_RATE_HZ = 100.0
"""Below this many of its 250 ticks/s over the outage, the sim stalled (below)."""
EXTERNAL_LOAD_CORES = 0.5 * os.cpu_count()
"""A stall is put down to other work on the machine, and the scenarios run once more, only when processes
that are not this test's took at least this many cores on average over the outage (half the machine's);
otherwise it fails the test."""


class OtherLoad:
    """CPU taken by processes that are not this test's (not pytest, not one carrying its marker), sampled
    every SAMPLE_S from /proc while the scenarios run: the machine's busy time minus this test's. The
    sampling itself costs about 1 % of a core (a scan of /proc for the marked processes, 3 ms), counted as
    this test's."""

    SAMPLE_S = 0.25

    def __init__(self):
        self.samples = []       # (monotonic s, machine busy s, {pid: CPU s} of this test's processes)
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, daemon=True)
        self._tick = os.sysconf('SC_CLK_TCK')

    def __enter__(self):
        self._thread.start()
        return self

    def __exit__(self, *exc):
        self._stop.set()
        self._thread.join()

    def sample(self):
        """(monotonic s, the machine's busy CPU s, {pid: CPU s} of this test's processes), now."""
        with open('/proc/stat') as stat:
            counters = [int(x) for x in stat.readline().split()[1:9]]
        busy = (sum(counters) - counters[3] - counters[4]) / self._tick        # all but idle and iowait
        pids = [os.getpid(), *processes_marked(os.environ[TEST_MARKER_VARIABLE])]
        cpu = {pid: process_cpu_seconds(pid) for pid in pids}
        return time.monotonic(), busy, {pid: seconds for pid, seconds in cpu.items() if seconds is not None}

    def _run(self):
        while not self._stop.wait(self.SAMPLE_S):
            self.samples.append(self.sample())

    def cores(self, begin, end):
        """Mean cores the others used over [begin, end] (monotonic s), or None with fewer than two samples.
        This test's CPU is summed from one sample to the next over the processes in both (one started in
        between counts whole): a process that ends takes only its CPU since its last sample out of the
        sum, at most SAMPLE_S of a core, which is then counted as the others'."""
        inside = [s for s in self.samples if begin <= s[0] <= end]
        if len(inside) < 2:
            return None
        ours = sum(sum(seconds - before[2].get(pid, 0.0) for pid, seconds in after[2].items())
                   for before, after in zip(inside, inside[1:]))
        span = inside[-1][0] - inside[0][0]
        return max(0.0, inside[-1][1] - inside[0][1] - ours) / span


def run_scenarios(output):
    # The default scheduler, not run_faults --sched-priority: at SCHED_FIFO this graph and its runner took
    # 150-200 % of a 2-core machine's CPU (ps), so on a slower machine, or where a graph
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


def outage_window(output, killed):
    """(kill, restart) of a scenario, on the monotonic clock run_faults and this test share."""
    series = np.load(output / 'logs' / killed / 'series.npz')
    return float(series['kill_time']), float(series['restart_time'])


def test_killed_nodes_fall_back_to_t_bias_and_recover(tmp_path, record_retry):
    # A 4 s outage. The sim's tick thread used to wait 1 s right after the SIGKILL in a futex of a
    # shared-memory port the killed node wrote to (user data is kept off shared memory since,
    # config/fastdds_udp_only.xml): a stall of the graph's own, which fails the test. With the machine
    # otherwise idle the graph and this runner took 0.44-1.48 of the 2 cores over an outage and the sim kept
    # 237-250 of its 250 ticks/s; a machine busy with other work starves them, at the default scheduler (the
    # sim at 0.36 of real time with others taking 1.53 cores; docs/notebook.md, "The stall in
    # the suite's fault test"). /proc/stat's busy time misses part of the graph's short bursts, so the
    # others' CPU reads low on a quiet machine: the gate errs towards failing. Only a stall with at
    # least EXTERNAL_LOAD_CORES of other work over its outage is run once more, and that retry is listed in
    # the suite's summary (record_retry). Every assertion below applies to the run kept, and a second stall
    # fails the test.
    with OtherLoad() as load:
        result, scenarios = run_scenarios(tmp_path / 'first')
    stalled = {k: (round(s['sim_rate_hz'], 1), s['sim_speed']) for k, s in scenarios.items()
               if s['sim_rate_hz'] <= STALLED_SIM_RATE_HZ}
    if stalled:
        # sim_speed (sim s per wall s, from the stamps) tells the sim's own stall from a runner that missed
        # the states it sent.
        others = {k: load.cores(*outage_window(tmp_path / 'first', k)) for k in stalled}
        report = (f'the graph stalled after the SIGKILL (states received per s over the outage, sim speed: '
                  f'{stalled}) while other processes took {others} of {os.cpu_count()} cores')
        assert all(c is not None and c >= EXTERNAL_LOAD_CORES for c in others.values()), report
        record_retry(report + '; running the scenarios once more')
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
    # needed; it is not asserted off: a sim that goes 0.5 s without a tick (its command_timeout) trips its
    # watchdog, the fail-safe answer to a stall. The 1 s stalls right after the SIGKILL were shared memory
    # (gone), but a machine busy with other work can still starve the sim that long (docs/notebook.md).
    assert '| motor_current_controller | jaic | yes |' in result.stdout
    assert '| controllers | jaic | yes |' in result.stdout


def test_other_load_counts_the_tests_own_processes_as_its_own():
    # The retry's gate: a busy process this test starts (it carries the test's marker) is the test's CPU, not
    # the others'. Compared with the child's own CPU time between the same two instants, so whatever else
    # the machine does drops out.
    load = OtherLoad()
    busy = subprocess.Popen(['python3', '-c', 'while True: pass'])
    try:
        time.sleep(0.5)
        (t0, _, ours0), child0 = load.sample(), process_cpu_seconds(busy.pid)
        time.sleep(2.0)
        (t1, _, ours1), child1 = load.sample(), process_cpu_seconds(busy.pid)
        ours0, ours1 = sum(ours0.values()), sum(ours1.values())
    finally:
        busy.kill()
        busy.wait()
    child_cores, ours_cores = (child1 - child0) / (t1 - t0), (ours1 - ours0) / (t1 - t0)
    assert child_cores > 0.2, child_cores                                  # it ran
    # ... and was counted as this test's: the rest is pytest's own (well under 0.05 of a core while it
    # sleeps) and /proc's clock ticks (0.01 s each, 0.005 cores over 2 s)
    assert -0.01 <= ours_cores - child_cores < 0.05, (ours_cores, child_cores)
