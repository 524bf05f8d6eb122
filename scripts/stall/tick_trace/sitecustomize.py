"""Measurement only (scripts/stall/watch_outage.sh puts this directory on PYTHONPATH): in the sim's process
(muscle_driver_sim, alone), record every real-time tick's wake-up and end (monotonic ns) and the deadline
clock's skipped count into a memory-mapped file, $AIC_TICK_TRACE_DIR/sim-<pid>.i64, which survives a SIGKILL.
Row 0 holds the number of rows written. Any other process: nothing."""
import os
import sys

_ROWS = 250 * 400


def _install() -> None:
    import time

    import numpy as np
    from kengoro_sim import muscle_driver_sim_node as sim_node

    trace = np.lib.format.open_memmap(os.path.join(os.environ['AIC_TICK_TRACE_DIR'], f'sim-{os.getpid()}.npy'),
                                      mode='w+', dtype=np.int64, shape=(_ROWS, 4))
    original = sim_node.MuscleDriverSimNode._on_control_timer

    named = []

    def traced(self):
        begin = time.monotonic_ns()
        if not named:       # the tick thread's name in /proc/<pid>/task/*/comm, for the watcher
            import ctypes
            ctypes.CDLL(None).prctl(15, b'sim_ticks', 0, 0, 0)      # PR_SET_NAME
            named.append(True)
        original(self)
        row = int(trace[0, 0]) + 1
        if row < _ROWS:
            trace[row] = (begin, time.monotonic_ns(), self._deadlines.skipped, self.sim.substeps_done)
            trace[0, 0] = row

    sim_node.MuscleDriverSimNode._on_control_timer = traced


if os.environ.get('AIC_TICK_TRACE_DIR') and sys.argv and os.path.basename(sys.argv[0]) == 'muscle_driver_sim':
    _install()
