"""Watch one run_faults run from outside the graph, every 20 ms until the run has written faults.json:

- every thread of every node the launcher started (state R/S/D, kernel wait channel, CPU ticks);
- this watcher's own wake-up lateness: a canary process of the default scheduler outside the graph, which
  is late when the machine gives no CPU to such processes;
- the machine's CPU counters (/proc/stat: user, nice, system, idle, iowait, irq, softirq, steal) and its CPU
  pressure (/proc/pressure/cpu, "some avg10");
- when a node's process disappears (the kill).

One JSON object per line in OUT.jsonl. usage: watch_faults.py RUN_OUTPUT_DIR OUT.jsonl"""
import glob
import json
import os
import re
import sys
import time

PERIOD_S = 0.02
GIVE_UP_S = 300.0


def thread_rows(pid: int) -> list:
    """(tid, name, state, utime + stime ticks, wchan) of every thread of ``pid``."""
    rows = []
    for task in glob.glob(f'/proc/{pid}/task/*'):
        try:
            with open(f'{task}/stat') as stat_file:
                stat = stat_file.read()
            with open(f'{task}/wchan') as wchan_file:
                wchan = wchan_file.read()
        except OSError:
            continue
        fields = stat[stat.rindex(')') + 2:].split()
        rows.append((task.rsplit('/', 1)[1], stat[stat.index('(') + 1:stat.rindex(')')], fields[0],
                     int(fields[11]) + int(fields[12]), wchan))
    return rows


def main(out_dir: str, out_path: str) -> None:
    records, nodes = [], {}
    start = expected_wake = time.monotonic()
    while time.monotonic() - start < GIVE_UP_S:
        for log in glob.glob(f'{out_dir}/logs/*/launch_graph.log'):
            with open(log, errors='replace') as lines:
                for match in re.finditer(r'started (\S+) \(pid (\d+)\)', lines.read()):
                    nodes.setdefault(int(match.group(2)), match.group(1))
        now = time.monotonic()
        sample = {'t': now, 'late': now - expected_wake, 'nodes': {}}
        for pid, name in list(nodes.items()):
            if os.path.exists(f'/proc/{pid}'):
                sample['nodes'][name] = thread_rows(pid)
            else:
                records.append({'t': now, 'gone': name, 'pid': pid})
                nodes[pid] = None
        nodes = {pid: name for pid, name in nodes.items() if name is not None}
        with open('/proc/stat') as stat:
            sample['cpu'] = [int(x) for x in stat.readline().split()[1:9]]
        try:
            with open('/proc/pressure/cpu') as pressure:
                sample['psi'] = pressure.readline().split()[1]
        except OSError:     # a kernel without pressure stall information
            sample['psi'] = None
        records.append(sample)
        if os.path.exists(f'{out_dir}/faults.json'):
            break
        expected_wake = time.monotonic() + PERIOD_S
        time.sleep(PERIOD_S)
    with open(out_path, 'w') as out:
        out.writelines(json.dumps(record) + '\n' for record in records)


if __name__ == '__main__':
    main(sys.argv[1], sys.argv[2])
