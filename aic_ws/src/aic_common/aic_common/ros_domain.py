"""ROS domain ids reserved for one graph at a time, so that tests, experiments and fault runs on one machine
never cross-talk over DDS. A reservation is an exclusive lock (flock) on ``<tmp>/aic_ros_domains/<id>.lock``,
held while the test runs and released by the kernel even if the process dies. Ids 1-101: the range whose
DDS ports stay clear of Linux's ephemeral ports (0 is everyone's default, so never taken)."""

import contextlib
import fcntl
import os
import tempfile
from pathlib import Path

DOMAIN_IDS = range(1, 102)
LOCK_DIR = Path(tempfile.gettempdir()) / 'aic_ros_domains'


@contextlib.contextmanager
def reserved_domain():
    """Yield a ROS domain id no other reservation holds; raise RuntimeError when every id is taken."""
    LOCK_DIR.mkdir(exist_ok=True)
    ids = list(DOMAIN_IDS)
    start = os.getpid() % len(ids)  # concurrent runs start their search at different ids
    for domain_id in ids[start:] + ids[:start]:
        lock = open(LOCK_DIR / f'{domain_id}.lock', 'w')
        try:
            fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            lock.close()
            continue
        try:
            yield domain_id
        finally:
            fcntl.flock(lock, fcntl.LOCK_UN)
            lock.close()
        return
    raise RuntimeError(f'every ROS domain id in {DOMAIN_IDS} is reserved ({LOCK_DIR})')


@contextlib.contextmanager
def isolated_ros_environment(environ=os.environ):
    """Point ``environ`` at a reserved domain with discovery limited to this host for the duration."""
    saved = {key: environ.get(key) for key in ('ROS_DOMAIN_ID', 'ROS_AUTOMATIC_DISCOVERY_RANGE')}
    with reserved_domain() as domain_id:
        environ['ROS_DOMAIN_ID'] = str(domain_id)
        environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
        try:
            yield domain_id
        finally:
            for key, value in saved.items():
                if value is None:
                    environ.pop(key, None)
                else:
                    environ[key] = value


@contextlib.contextmanager
def graph_domain(environ=os.environ):
    """The domain a tool that starts its own graph (run_experiment, run_faults) runs it on: the user's
    ROS_DOMAIN_ID when set (to watch the graph from another shell), otherwise a reserved one with
    discovery limited to this host, so that two runs on one machine never drive each other's nodes."""
    if environ.get('ROS_DOMAIN_ID', '').strip():
        yield int(environ['ROS_DOMAIN_ID'])
        return
    with isolated_ros_environment(environ) as domain_id:
        yield domain_id
