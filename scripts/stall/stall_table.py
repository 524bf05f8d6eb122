"""The table of docs/notebook.md "The stall after a SIGKILL" from the runs of watch_faults.sh: per run and
killed node, the fewest states the runner received in a 1-s window of the 3 s settle before the kill and of the
outage, the test's sim_rate_hz and sim_speed, and the canary's longest wake-up delay before and in the outage.

usage: stall_table.py RUNS_DIR"""
import glob
import json
import sys

import numpy as np

OUTAGE_S = 4.0
BEFORE_S = 3.0
"""The settle: the elbow held at its target before the kill (test_faults: --settle 3)."""


def canary_late(late: np.ndarray, begin: float, end: float) -> str:
    inside = (late[:, 0] > begin) & (late[:, 0] < end) if len(late) else np.zeros(0, bool)
    return f'{late[inside, 1].max():.2f}' if inside.any() else '-'


def rows(runs_dir: str):
    for run in sorted(glob.glob(f'{runs_dir}/*/')):
        try:
            with open(f'{run}out/faults.json') as faults:
                scenarios = json.load(faults)['scenarios']
        except (OSError, ValueError, KeyError):
            continue        # a run that did not finish
        watch = []
        if glob.glob(f'{run}watch.jsonl'):
            with open(f'{run}watch.jsonl') as lines:
                watch = [json.loads(line) for line in lines]
        late = np.array([(r['t'], r['late']) for r in watch if 'late' in r]).reshape(-1, 2)
        for scenario in scenarios:
            series = np.load(f"{run}out/logs/{scenario['killed']}/series.npz")
            kill = float(series['kill_time'])
            received = series['tension_t']
            before = np.histogram(received, np.arange(kill - BEFORE_S, kill + 1e-9, 1.0))[0]
            during = np.histogram(received, np.arange(kill, kill + OUTAGE_S + 1e-9, 1.0))[0]
            speed = scenario.get('sim_speed')
            yield (run.rstrip('/').rsplit('/', 1)[1], scenario['killed'], before.min(), during.min(),
                   round(scenario['sim_rate_hz']), '-' if speed is None else f'{speed:.2f}',
                   canary_late(late, kill - BEFORE_S, kill), canary_late(late, kill, kill + OUTAGE_S))


def main(runs_dir: str) -> None:
    print('| run | killed | fewest states/s before the kill | fewest states/s in the outage | sim_rate_hz '
          '| sim_speed | canary late before (s) | canary late in the outage (s) |')
    print('|---|---|---|---|---|---|---|---|')
    for row in rows(runs_dir):
        print('| ' + ' | '.join(str(x) for x in row) + ' |')


if __name__ == '__main__':
    main(sys.argv[1])
