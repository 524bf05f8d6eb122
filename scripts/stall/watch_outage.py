"""Watch one run_faults run from outside the graph at 20 Hz until it has written faults.json (measurement
for docs/notebook.md, "The stall in the suite's fault test", 2026-12-22; not run by the suite):

- every process whose environment holds AIC_WATCH_MARKER=<marker> (the runner, the launcher, every node, the
  restarted one): its CPU time (utime + stime, clock ticks, every thread);
- every thread of the sim (muscle_driver_sim): state, CPU time, the system call it is in (number, first
  argument: a futex's address; the sim's /dev/shm mappings once a second, to tell a shared-memory futex), and /proc/.../schedstat (ns on a CPU, ns
  waiting on a run queue, timeslices): a thread that waits on the run queue is starved of CPU, one that
  sleeps is waiting for something (its deadline, the GIL, a lock);
- once a second, the shared-memory ports each marked process listens on (the ``fastrtps_port<N>_el`` lock file
  a port's listener keeps open): whose port a futex of the sim's is in;
- the machine: /proc/stat's CPU counters (everyone's CPU; the others' = all minus the marked processes),
  /proc/loadavg, and this watcher's own wake-up lateness (a canary of the default scheduler).

One JSON object per line in OUT.jsonl. usage: watch_outage.py MARKER RUN_OUTPUT_DIR OUT.jsonl"""
import glob
import json
import os
import sys
import time

PERIOD_S = 0.05
GIVE_UP_S = 400.0


def read(path: str) -> str:
    with open(path, 'rb') as handle:
        return handle.read().decode(errors='replace')


def process_name(argv: list) -> str:
    if not argv:
        return '?'
    words = [os.path.basename(w) for w in argv[:3]]
    if 'launch_graph.sh' in words:
        return 'launcher'
    if 'component_container' in words:
        return 'controllers' if argv.count('--node') > 1 else 'container:' + argv[argv.index('--node') + 1]
    if len(argv) > 1 and os.path.basename(argv[0]).startswith('python'):
        return os.path.basename(argv[1])
    return words[0]


def cpu_ticks(stat: str) -> int:
    fields = stat[stat.rindex(')') + 2:].split()
    return int(fields[11]) + int(fields[12])


def main(marker: str, out_dir: str, out_path: str) -> None:
    needle = f'AIC_WATCH_MARKER={marker}'.encode()
    ours = {}           # pid -> name, or None when not ours
    records = []
    shm_maps_read = {}
    ports_read = {}
    start = expected_wake = time.monotonic()
    while time.monotonic() - start < GIVE_UP_S:
        now = time.monotonic()
        sample = {'t': now, 'wall': time.time(), 'late': now - expected_wake, 'procs': {}, 'sim_threads': {}}
        for entry in os.listdir('/proc'):
            if not entry.isdigit():
                continue
            pid = int(entry)
            if pid not in ours:
                try:
                    environ = open(f'/proc/{pid}/environ', 'rb').read().split(b'\0')
                    argv = open(f'/proc/{pid}/cmdline', 'rb').read().decode(errors='replace').split('\0')
                except OSError:
                    continue
                if needle not in environ:
                    # A process that exec()s later (a node after its fork) is looked at again until then.
                    if not argv or argv == ['']:
                        continue
                    ours[pid] = None
                    continue
                ours[pid] = process_name([a for a in argv if a])
            if ours[pid] is None:
                continue
            try:
                # Re-read: a node's fork runs the launcher's command line until it exec()s.
                ours[pid] = name = process_name([a for a in read(f'/proc/{pid}/cmdline').split('\0') if a])
                sample['procs'][str(pid)] = (name, cpu_ticks(read(f'/proc/{pid}/stat')))
            except OSError:
                continue
            if now - ports_read.get(pid, 0.0) > 1.0:
                ports_read[pid] = now
                try:
                    links = [os.readlink(f'/proc/{pid}/fd/{fd}') for fd in os.listdir(f'/proc/{pid}/fd')]
                except OSError:
                    links = []
                sample.setdefault('listens', {})[str(pid)] = sorted(
                    link.rsplit('/', 1)[1] for link in links if 'fastrtps_port' in link and link.endswith('_el'))
            if name == 'muscle_driver_sim':
                for task in glob.glob(f'/proc/{pid}/task/*'):
                    try:
                        stat = read(f'{task}/stat')
                        run_ns, wait_ns, slices = read(f'{task}/schedstat').split()
                        syscall = read(f'{task}/syscall').split()[:2]     # number and first argument
                    except OSError:
                        continue
                    sample['sim_threads'][task.rsplit('/', 1)[1]] = (
                        stat[stat.index('(') + 1:stat.rindex(')')], stat[stat.rindex(')') + 2], int(run_ns),
                        int(wait_ns), int(slices), syscall)
                if now - shm_maps_read.get(pid, 0.0) > 1.0:      # where a futex in shared memory lives
                    shm_maps_read[pid] = now
                    sample['sim_shm_maps'] = [line.split()[0] + ' ' + line.split()[-1]
                                              for line in read(f'/proc/{pid}/maps').splitlines()
                                              if '/dev/shm/' in line]
        sample['cpu'] = [int(x) for x in read('/proc/stat').splitlines()[0].split()[1:9]]
        sample['load'] = float(read('/proc/loadavg').split()[0])
        records.append(sample)
        if os.path.exists(f'{out_dir}/faults.json'):
            break
        expected_wake = time.monotonic() + PERIOD_S
        time.sleep(PERIOD_S)
    with open(out_path, 'w') as out:
        out.writelines(json.dumps(record) + '\n' for record in records)


if __name__ == '__main__':
    main(*sys.argv[1:4])
