"""Per scenario of the watch_outage.sh runs: the sim's ticks over the outage (from its own trace), the states
the runner received, the CPU of every process of the graph and of everyone else over the outage, the sim's
tick thread's time on and waiting for a CPU, and what ran in the worst 0.5 s of the outage.

usage: outage_table.py [--summary] RUN_DIR...   (one JSON line per scenario and the table; --summary: only the
table per variant of watch_outage.sh, transport and controlled load)"""
import glob
import json
import os
import sys

import numpy as np

HZ = os.sysconf('SC_CLK_TCK')
WINDOW_S = 0.5


def load_watch(path):
    with open(path) as lines:
        return [json.loads(line) for line in lines]


def cpu_between(watch, begin, end):
    """(cores used per process name over [begin, end], cores of everyone else, load average at begin)."""
    inside = [s for s in watch if begin <= s['t'] <= end]
    if len(inside) < 2:
        return {}, None, None
    first, last = inside[0], inside[-1]
    span = last['t'] - first['t']
    per = {}
    for pid, (name, ticks) in last['procs'].items():
        before = first['procs'].get(pid)
        if before is None:      # started inside the window: from its first sample
            before = next(s['procs'][pid] for s in inside if pid in s['procs'])
        per[name] = per.get(name, 0.0) + (ticks - before[1]) / HZ / span
    for pid, (name, ticks) in first['procs'].items():      # died inside the window (the killed one)
        if pid not in last['procs']:
            final = [s['procs'][pid][1] for s in inside if pid in s['procs']][-1]
            per[name] = per.get(name, 0.0) + (final - ticks) / HZ / span
    busy = lambda c: sum(c) - c[3] - c[4]       # everything but idle and iowait
    everyone = (busy(last['cpu']) - busy(first['cpu'])) / HZ / span
    return per, everyone - sum(per.values()), first['load']


def tick_thread(watch, begin, end):
    """(fraction of [begin, end] the sim's tick thread ran, fraction it waited on a run queue, mean wait per
    time slice in ms), from schedstat. Threads started by the tick thread inherit its name: the tick thread
    is the one of them that ran most."""
    inside = [s for s in watch if begin <= s['t'] <= end and s['sim_threads']]
    if len(inside) < 2:
        return None, None, None
    first, last = inside[0], inside[-1]
    named = [tid for tid, v in last['sim_threads'].items() if v[0] == 'sim_ticks' and tid in first['sim_threads']]
    if not named:
        return None, None, None
    tid = max(named, key=lambda t: last['sim_threads'][t][2])
    a, b = first['sim_threads'][tid], last['sim_threads'][tid]
    span = last['t'] - first['t']
    slices = max(1, b[4] - a[4])
    return (b[2] - a[2]) * 1e-9 / span, (b[3] - a[3]) * 1e-9 / span, (b[3] - a[3]) * 1e-6 / slices


def scenarios(run_dir):
    faults = json.load(open(f'{run_dir}/out/faults.json'))['scenarios']
    watch = load_watch(f'{run_dir}/watch.jsonl')
    try:
        variant = json.load(open(f'{run_dir}/variant.json'))
    except OSError:
        variant = {'transport': 'shm', 'busy': 0}       # the first runs, before the variants
    for scenario in faults:
        killed = scenario['killed']
        log_dir = f'{run_dir}/out/logs/{killed}'
        series = np.load(f'{log_dir}/series.npz')
        kill, restart = float(series['kill_time']), float(series['restart_time'])
        sim_pid = None
        for line in open(f'{log_dir}/launch_graph.log'):
            if line.startswith('launch_graph: started muscle_driver_sim (pid '):
                sim_pid = int(line.split('(pid ')[1].split(')')[0])
        trace = np.load(f'{run_dir}/ticks/sim-{sim_pid}.npy', mmap_mode='r')
        ticks = np.array(trace[1:int(trace[0, 0]) + 1])
        begin_s = ticks[:, 0] * 1e-9
        inside = (begin_s >= kill) & (begin_s <= restart)
        outage_ticks = ticks[inside]
        gaps = np.diff(begin_s[inside]) if inside.sum() > 1 else np.array([0.0])
        worst = int(np.argmax(gaps)) if len(gaps) else 0
        # The worst 0.5 s of the outage: the window with the fewest ticks.
        edges = np.arange(kill, restart - WINDOW_S + 1e-9, 0.05)
        counts = np.array([((begin_s >= e) & (begin_s < e + WINDOW_S)).sum() for e in edges])
        worst_start = float(edges[np.argmin(counts)])
        per, others, load = cpu_between(watch, kill, restart)
        worst_per, worst_others, _ = cpu_between(watch, worst_start, worst_start + WINDOW_S)
        ran, waited, wait_per_slice = tick_thread(watch, kill, restart)
        worst_ran, worst_waited, worst_wait_per_slice = tick_thread(watch, worst_start, worst_start + WINDOW_S)
        step_ms = (ticks[inside, 1] - ticks[inside, 0]) * 1e-6
        settle = (begin_s >= kill - 3.0) & (begin_s < kill)
        restart_out = f"{scenario['output_back_s']}"
        yield {'run': os.path.basename(run_dir.rstrip('/')), 'killed': killed, 'transport': variant['transport'],
               'busy': variant['busy'],
               'load1': load, 'sim_ticks_hz': len(outage_ticks) / (restart - kill),
               'sim_ticks_settle_hz': settle.sum() / 3.0,
               'runner_states_hz': scenario['sim_rate_hz'], 'sim_speed': scenario['sim_speed'],
               'skipped_in_outage': int(outage_ticks[-1, 2] - outage_ticks[0, 2]) if len(outage_ticks) else None,
               'worst_gap_s': float(gaps[worst]) if len(gaps) else None,
               'worst_gap_at_s': float(begin_s[inside][worst] - kill) if len(gaps) else None,
               'step_ms_p50_max': (float(np.median(step_ms)), float(step_ms.max())) if len(step_ms) else None,
               'worst_window_at_s': worst_start - kill, 'worst_window_ticks_hz': float(counts.min() / WINDOW_S),
               'tick_thread_run_wait': (ran, waited, wait_per_slice),
               'tick_thread_run_wait_worst': (worst_ran, worst_waited, worst_wait_per_slice),
               'cpu_cores': {k: round(v, 3) for k, v in sorted(per.items(), key=lambda kv: -kv[1])},
               'others_cores': others,
               'cpu_cores_worst': {k: round(v, 3) for k, v in sorted(worst_per.items(), key=lambda kv: -kv[1])},
               'others_cores_worst': worst_others, 'output_back_s': restart_out,
               'restart_attempts': scenario['restart_attempts'], 'safe_tension_after_s':
                   scenario['safe_tension_after_s']}


def fmt_cores(per, limit=4):
    return ', '.join(f'{k.replace("muscle_", "").replace("_controller", "")} {v:.2f}'
                     for k, v in list(per.items())[:limit])


STALLED_STATES_HZ = 100.0
"""tests/test_faults.py's STALLED_SIM_RATE_HZ: fewer states a second than this over the outage is its stall."""
LONG_GAP_S = 0.5


def summary(rows):
    """Per variant and killed process: runs, the test's stalls, outages with a gap of the sim's ticks of at
    least LONG_GAP_S, the longest gap, the sim's ticks/s in the outage, the others' CPU, the load."""
    print('| transport | extra busy loops | killed | runs | test\'s stalls (runner < 100 states/s) '
          f'| outages with a sim gap >= {LONG_GAP_S} s | longest sim gap (s) | sim ticks/s in outage, min / median '
          '| graph cores / others (outage, mean) | load (1 min) |')
    print('|---|---|---|---|---|---|---|---|---|---|')
    keys = sorted({(r['transport'], r['busy'], r['killed']) for r in rows})
    for transport, busy, killed in keys:
        group = [r for r in rows if (r['transport'], r['busy'], r['killed']) == (transport, busy, killed)]
        gaps = [r['worst_gap_s'] or 0.0 for r in group]
        ticks = [r['sim_ticks_hz'] for r in group]
        graph = np.mean([sum(r['cpu_cores'].values()) for r in group])
        others = np.mean([r['others_cores'] or 0.0 for r in group])
        loads = [r['load1'] for r in group if r['load1'] is not None]
        print(f"| {transport} | {busy} | {killed} | {len(group)} "
              f"| {sum(r['runner_states_hz'] <= STALLED_STATES_HZ for r in group)} "
              f"| {sum(g >= LONG_GAP_S for g in gaps)} | {max(gaps):.3f} | {min(ticks):.0f} / {np.median(ticks):.0f} "
              f"| {graph:.2f} / {others:.2f} | {min(loads):.1f}-{max(loads):.1f} |")


def main(run_dirs):
    only_summary = run_dirs[:1] == ['--summary']
    run_dirs = run_dirs[1:] if only_summary else run_dirs
    rows = []
    for run_dir in run_dirs:
        for pattern in sorted(glob.glob(run_dir)) or [run_dir]:
            try:
                rows += list(scenarios(pattern))
            except (OSError, KeyError, ValueError, StopIteration) as error:
                print(f'{pattern}: {error!r}', file=sys.stderr)
    if only_summary:
        summary(rows)
        return
    for row in rows:
        print(json.dumps(row))
    print('| run | killed | load (1 min) | sim ticks/s settle / outage | runner states/s | sim_speed | skipped '
          '| worst gap (s, at) | tick thread ran / waited for CPU | graph cores / others | worst 0.5 s: ticks/s, '
          'cores by process, others |')
    print('|---|---|---|---|---|---|---|---|---|---|---|')
    for r in rows:
        graph = sum(r['cpu_cores'].values())
        ran, waited, per_slice = r['tick_thread_run_wait']
        print(f"| {r['run']} | {r['killed']} | {r['load1']:.2f} | {r['sim_ticks_settle_hz']:.0f} / "
              f"{r['sim_ticks_hz']:.0f} | {r['runner_states_hz']:.0f} | {r['sim_speed'] or 0:.2f} "
              f"| {r['skipped_in_outage']} | {r['worst_gap_s']:.3f} at {r['worst_gap_at_s']:.2f} "
              f"| {ran or 0:.2f} / {waited or 0:.2f} ({per_slice or 0:.1f} ms a wake-up) | {graph:.2f} / {r['others_cores'] or 0:.2f} "
              f"| {r['worst_window_ticks_hz']:.0f}: {fmt_cores(r['cpu_cores_worst'])}; others "
              f"{r['others_cores_worst'] or 0:.2f} |")


if __name__ == '__main__':
    main(sys.argv[1:])
