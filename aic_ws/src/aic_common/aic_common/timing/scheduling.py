"""Scheduling of a node's process: SCHED_FIFO priority and CPU affinity for every thread, and the
/proc readings of a process (alive, its threads, its CPU time)."""

import os


def parse_cpu_list(text: str) -> set:
    """CPU numbers from '0,2' or '0-3' or '' (every CPU: empty set)."""
    cpus = set()
    for part in filter(None, (p.strip() for p in text.split(','))):
        first, _, last = part.partition('-')
        cpus.update(range(int(first), int(last or first) + 1))
    return cpus


def process_threads() -> list:
    """Thread ids of this process (Linux: /proc/self/task), the middleware's threads among them."""
    return sorted(int(tid) for tid in os.listdir('/proc/self/task'))


def _stat_fields(pid: int):
    """The fields of /proc/``pid``/stat after the command name (state first), or None once it has gone."""
    try:
        with open(f'/proc/{pid}/stat') as stat:
            return stat.read().rsplit(')', 1)[1].split()
    except (FileNotFoundError, ProcessLookupError, IndexError):
        return None


def alive(pid: int) -> bool:
    """Whether process ``pid`` runs (a zombie has exited; Linux /proc)."""
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    fields = _stat_fields(pid)
    return fields is not None and fields[0] != 'Z'


def process_cpu_seconds(pid: int):
    """CPU time (s, user + system, every thread) process ``pid`` has used so far, from /proc; None once it has
    gone."""
    fields = _stat_fields(pid)
    # Fields after the name: state, ppid, ..., utime and stime are the 12th and 13th.
    return None if fields is None else (int(fields[11]) + int(fields[12])) / os.sysconf('SC_CLK_TCK')


def apply_scheduling(logger, priority: int, cpus: str) -> None:
    """Give every thread of the process (the executor's, the sim's tick loop, the middleware's receive and
    event threads: a sample waits for the slowest of them) the SCHED_FIFO ``priority`` (0: leave the
    default time-sharing scheduler) and the CPU affinity ``cpus`` ('' = any); threads started later inherit
    both from the thread that starts them. Linux sets both per thread, so each is set by its id. Where the
    process may not (no CAP_SYS_NICE, no rtprio limit, a CPU it does not have), the node says so in one
    warning and runs on as it is: a robot's controller must not refuse to start over a priority."""
    threads = process_threads()
    if cpus:
        try:
            wanted = parse_cpu_list(cpus)
            for tid in threads:
                os.sched_setaffinity(tid, wanted)
            logger.info(f'CPU affinity {sorted(os.sched_getaffinity(0))} for {len(threads)} threads')
        except (OSError, ValueError) as error:
            logger.warning(f'CPU affinity {cpus!r} refused ({error}); running on CPUs '
                           f'{sorted(os.sched_getaffinity(0))}')
    if priority:
        try:
            for tid in threads:
                os.sched_setscheduler(tid, os.SCHED_FIFO, os.sched_param(priority))
            logger.info(f'SCHED_FIFO priority {priority} for {len(threads)} threads')
        except OSError as error:
            for tid in threads:     # all or none: a half real-time process only inverts priorities
                try:
                    os.sched_setscheduler(tid, os.SCHED_OTHER, os.sched_param(0))
                except OSError:
                    pass
            logger.warning(f'SCHED_FIFO priority {priority} refused ({error}): running on the default '
                           'scheduler; the process needs CAP_SYS_NICE or an rtprio limit (ulimit -r)')


_process_scheduling = {}
"""The scheduling the first node of this process asked for: {'priority', 'cpus', 'node'} (empty before)."""


def _cpu_set(cpus: str):
    """The CPUs of a ``cpu_affinity`` text ('0,1' and '0-1' are the same), or the text if it is none."""
    try:
        return frozenset(parse_cpu_list(cpus))
    except ValueError:
        return cpus


def apply_node_scheduling(node_name: str, logger, priority: int, cpus: str) -> None:
    """``apply_scheduling`` for a node's ``sched_priority`` and ``cpu_affinity``. Linux schedules threads, not
    nodes: both apply to the whole process, so every node of a process (a component container's) must ask
    for the same. The first node sets them; a later node that asks for the same applies them again (threads
    started since get them too), one that asks for other values is refused with ValueError naming both
    nodes: silently the last would win and, say, put a node meant to be real-time on the default
    scheduler."""
    if _process_scheduling and (_process_scheduling['priority'], _cpu_set(_process_scheduling['cpus'])) != (
            priority, _cpu_set(cpus)):
        raise ValueError(
            f"node {node_name} asks for sched_priority {priority} and cpu_affinity {cpus!r}, but node "
            f"{_process_scheduling['node']} of the same process asked for {_process_scheduling['priority']} and "
            f"{_process_scheduling['cpus']!r}: both apply to the whole process (every node of a container), so "
            'give every node of the process the same')
    _process_scheduling.update(priority=priority, cpus=cpus, node=_process_scheduling.get('node', node_name))
    apply_scheduling(logger, priority, cpus)


def leave_realtime_scheduling(policy: int = os.SCHED_OTHER) -> None:
    """Put every thread of this process on ``policy``: the default time-sharing scheduler, at priority 0 (a
    process may always lower its own), or SCHED_IDLE (only the CPU time no other thread wants). A process a
    SCHED_FIFO node starts inherits the node's policy; a helper off the tick path (the live viewer, drawing
    in software) would then take the CPU from the graph at the graph's own priority, whatever its niceness.
    Threads started later inherit the caller's policy; those a library started at import (OpenBLAS's) are
    set one by one."""
    for tid in process_threads():
        try:
            os.sched_setscheduler(tid, policy, os.sched_param(0))
        except OSError:     # a thread that has just exited
            pass
