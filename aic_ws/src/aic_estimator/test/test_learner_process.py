"""muscle_model_learner as its own process: it leaves the CPU to the control loop (issue 17: the 500 Hz loop
must not miss more ticks with it on)."""

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

PACKAGE_DIR = Path(__file__).resolve().parents[1]


def _thread_policies(pid: int) -> list:
    """The scheduling policy of every thread of ``pid`` (thread ids are system-wide)."""
    result = []
    for task in Path(f'/proc/{pid}/task').iterdir():
        try:
            result.append(os.sched_getscheduler(int(task.name)))
        except OSError:     # a thread that has just exited
            continue
    return result


def test_the_learner_runs_every_thread_at_the_idle_policy():
    env = dict(os.environ, PYTHONPATH=f'{PACKAGE_DIR}:{os.environ.get("PYTHONPATH", "")}')
    learner = subprocess.Popen([sys.executable, '-m', 'aic_estimator.muscle_model_learner_node', '--ros-args',
                                '-p', 'robot_model:=elbow'], env=env, stdout=subprocess.PIPE,
                               stderr=subprocess.STDOUT, text=True)
    try:
        lines = []
        deadline = time.monotonic() + 60.0
        while not any('muscle_model_learner for elbow' in line for line in lines):
            assert time.monotonic() < deadline and learner.poll() is None, ''.join(lines)
            lines.append(learner.stdout.readline())
        threads = _thread_policies(learner.pid)
        # The middleware's and OpenBLAS's threads too (there are several by now): only idle CPU for them.
        assert len(threads) > 1
        assert threads == [os.SCHED_IDLE] * len(threads)
        learner.send_signal(signal.SIGINT)
        assert learner.wait(timeout=30) == 0
    finally:
        if learner.poll() is None:
            learner.kill()
            learner.wait()
