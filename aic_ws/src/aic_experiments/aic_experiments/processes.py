"""The processes of the graphs the tools start, through Linux's /proc: stopping what was started in sessions
of its own (a launcher and its nodes, a restarted node), which processes launch_graph.sh reports it started
and the CPU time each has used, and the machine they run on."""

import os
import platform
import re
import signal
import subprocess
from pathlib import Path

from aic_common.timing.scheduling import process_cpu_seconds


def kill_session(session_id: int) -> list:
    """SIGKILL every process of the session ``session_id`` (Linux /proc); returns their command lines."""
    killed = []
    for entry in Path('/proc').iterdir():
        if not entry.name.isdigit():
            continue
        pid = int(entry.name)
        try:
            if os.getsid(pid) != session_id:
                continue
            if (entry / 'stat').read_text().rsplit(')', 1)[1].split()[0] == 'Z':
                continue  # exited, waiting to be reaped
            command = (entry / 'cmdline').read_bytes().replace(b'\0', b' ').decode(errors='replace').strip()
            os.kill(pid, signal.SIGKILL)
        except (ProcessLookupError, PermissionError, FileNotFoundError):
            continue
        killed.append(f'{pid} {command[:80]}')
    return killed


def stop_launched(processes, timeout: float) -> tuple:
    """Stop processes started in sessions of their own (a launcher and its nodes, a restarted node): SIGINT to
    each still running (a launcher stops its nodes, the recorder finishes its bag), then, once it has exited
    or after ``timeout`` s, SIGKILL to everything left in its session (the nodes run in process groups of
    their own, so killing a group would orphan them), and reap it. Returns (the processes that did not stop
    within the timeout, the command lines of the processes killed)."""
    processes = [process for process in processes if process is not None]
    for process in processes:
        if process.poll() is None:
            process.send_signal(signal.SIGINT)
    late, killed = [], []
    for process in processes:
        try:
            process.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            late.append(process)
        killed += kill_session(process.pid)
        process.wait()
    return late, killed


def machine_description() -> str:
    """CPU model, cores and OS, e.g. 'Intel(R) Xeon(R) ... x 2 cores, Linux 6.1 x86_64, Python 3.11'."""
    cpu = platform.processor() or platform.machine()
    try:
        for line in Path('/proc/cpuinfo').read_text().splitlines():
            if line.startswith('model name'):
                cpu = line.split(':', 1)[1].strip()
                break
    except OSError:
        pass
    return (f'{cpu} x {os.cpu_count()} cores, {platform.system()} {platform.release()} {platform.machine()}, '
            f'Python {platform.python_version()}')


STARTED = re.compile(r'^launch_graph: started (\S+) \(pid (\d+)\)', re.MULTILINE)
"""launch_graph.sh's line for each process it starts: a node's name, or a container's (``controllers``)."""


def launched_processes(log_text: str) -> dict:
    """pid -> name of every process launch_graph.sh reports started in its output ``log_text``."""
    return {int(pid): name for name, pid in STARTED.findall(log_text)}


def node_cpu_seconds(processes: dict) -> dict:
    """CPU time (s, user + system, every thread) of each process of ``processes`` (pid -> name) still
    running, by name, from /proc."""
    seconds = {name: process_cpu_seconds(pid) for pid, name in processes.items()}
    return {name: value for name, value in seconds.items() if value is not None}


def cpu_per_tick_ms(before: dict, after: dict, ticks: float) -> dict:
    """ms of CPU per tick of each node between two ``node_cpu_seconds`` readings."""
    return {name: (after[name] - before[name]) * 1e3 / ticks for name in after if name in before and ticks > 0}
