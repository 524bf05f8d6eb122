"""The sim's live view: MuJoCo's passive viewer on the actual robot, every wire coloured by its load-cell
tension on the videos' scale. No rclpy.

Off the tick path, in two parts. ``LiveViewer`` lives in the sim's process: a thread of its own takes
VIEWER_RATE_HZ times a second a snapshot of the sim (a copy of its qpos and tensions, made under the tick's
lock in microseconds) and writes it into a small memory-mapped state file. The viewer itself is a process of
its own (``python -m aic_render.viewer``) at a lower priority (VIEWER_NICE): it reads the newest state,
poses its display model (``scene.DisplayModel``, the sim's MJCF) and hands it to MuJoCo's viewer. The sim
shares no lock, no GL and no interpreter with it: a tick never waits for a frame, and a GL driver that
fails takes only the view down. Closing the window ends the view, not the sim; where no window can open (no
display) one warning says why. The viewer's lines reach the sim's log."""

import argparse
import os
import signal
import subprocess
import sys
import tempfile
import threading
import time

import numpy as np

from aic_common.constants import KGF
from aic_common.timing.scheduling import leave_realtime_scheduling

VIEWER_RATE_HZ = 30.0
"""Snapshots a second handed to the viewer: smooth motion on a screen; more only takes CPU from the graph."""

VIEWER_NICE = 10
"""Niceness of the viewer's process: on a machine short of cores the graph's processes come first."""

SOFTWARE_RENDER_THREADS = '1'
"""LP_NUM_THREADS of the viewer's process unless set: without a GPU (Mesa's llvmpipe) its drawing then takes
at most one core; llvmpipe's default is a thread per core."""

CLOSE_TIMEOUT = 2.0
"""s the viewer waits for MuJoCo's render thread to finish its frame when it closes (a software renderer
starved by the graph takes seconds over one), before its process exits anyway; the sim waits that and
STOP_MARGIN for the viewer's process, then kills it."""

STOP_MARGIN = 3.0
"""s more the sim gives the viewer's process to start up its Python before it is killed."""

WINDOW_HEIGHT_PX = 720
"""px: the window height the wires' drawn width is set for (as in the videos, at the first camera)."""


def _state_size(nq: int, muscles: int) -> int:
    """Floats of the state file: a sequence number (odd while being written), the sim time (s), qpos,
    the load-cell tensions (N)."""
    return 2 + nq + muscles


class LiveViewer:
    """The viewer of the sim of ``robot_model`` (as the sim loaded it; ``model_error_scale`` as the sim's),
    fed by ``snapshot()`` -> (qpos, load-cell tensions N in the description's muscle order, sim time s);
    ``info`` and ``warning`` take a line of log."""

    def __init__(self, robot_model: str, model_error_scale: float, nq: int, muscles: int, snapshot, info,
                 warning):
        self._command_args = ['--robot-model', robot_model, '--model-error-scale', repr(float(model_error_scale))]
        self._size = _state_size(nq, muscles)
        self._nq = nq
        self._snapshot = snapshot
        self._info, self._warning = info, warning
        self._stop = threading.Event()
        self._threads = []
        self._process = None
        self._path = None
        self.snapshots = 0
        """States written for the viewer."""

    def start(self) -> None:
        directory = '/dev/shm' if os.path.isdir('/dev/shm') else None
        fd, self._path = tempfile.mkstemp(prefix='aic_viewer_', suffix='.state', dir=directory)
        os.close(fd)
        self._state = np.memmap(self._path, dtype=np.float64, mode='w+', shape=(self._size,))
        env = dict(os.environ)
        env.setdefault('LP_NUM_THREADS', SOFTWARE_RENDER_THREADS)
        self._process = subprocess.Popen(
            [sys.executable, '-m', 'aic_render.viewer', '--state', self._path, *self._command_args],
            stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=env)
        self._threads = [threading.Thread(target=self._copy, name='viewer_snapshots', daemon=True),
                         threading.Thread(target=self._relay, name='viewer_log', daemon=True)]
        for thread in self._threads:
            thread.start()

    def stop(self) -> None:
        """Close the viewer (if still open) and remove its state file."""
        self._stop.set()
        if self._process is not None and self._process.poll() is None:
            self._process.send_signal(signal.SIGTERM)
            try:
                self._process.wait(CLOSE_TIMEOUT + STOP_MARGIN)
            except subprocess.TimeoutExpired:
                self._warning('viewer did not close in time: killed')
                self._process.kill()
                self._process.wait()
        for thread in self._threads:
            thread.join(CLOSE_TIMEOUT)
        if self._path is not None:
            os.unlink(self._path)
            self._path = None

    def wait(self, timeout: float):
        """The viewer process's exit status once it has exited within ``timeout`` s, else None."""
        try:
            return self._process.wait(timeout)
        except subprocess.TimeoutExpired:
            return None

    def _copy(self) -> None:
        state, nq = self._state, self._nq
        period = 1.0 / VIEWER_RATE_HZ
        while not self._stop.is_set() and self._process.poll() is None:
            qpos, tension, sim_time = self._snapshot()
            state[0] += 1.0                  # odd: being written
            state[1] = sim_time
            state[2:2 + nq] = qpos
            state[2 + nq:] = tension
            state[0] += 1.0
            self.snapshots += 1
            self._stop.wait(period)

    def _relay(self) -> None:
        for line in self._process.stdout:
            line = line.rstrip()
            if line:
                (self._warning if line.startswith('viewer not opened') else self._info)(line)


# --- the viewer's process ----------------------------------------------------------------------------------
def _read_state(state, nq: int):
    """(qpos, tensions, sim time) of the newest complete state, or None while the first is not written."""
    while True:
        before = state[0]
        if before == 0.0:
            return None
        if before % 2.0 == 1.0:
            time.sleep(0.0005)
            continue
        values = np.array(state)
        if values[0] == before and state[0] == before:
            return values[2:2 + nq], values[2 + nq:], float(values[1])


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog='aic_render.viewer', description='The live viewer the sim starts.')
    parser.add_argument('--state', required=True, help='memory-mapped state file the sim writes')
    parser.add_argument('--robot-model', required=True)
    parser.add_argument('--model-error-scale', type=float, required=True)
    options = parser.parse_args(argv)
    stop = threading.Event()
    for signum in (signal.SIGTERM, signal.SIGINT):
        signal.signal(signum, lambda *_: stop.set())
    leave_realtime_scheduling()     # inherited from a sim at sched_priority > 0: 79 % of its ticks missed
    try:
        os.nice(VIEWER_NICE)
    except OSError:
        pass
    parent = os.getppid()
    try:
        import glfw
        import mujoco
        import mujoco.viewer

        from kengoro_description import load_description

        from .scene import DisplayModel, fit_camera, geom_ends, geom_points
        # The passive viewer waits forever for a window that GLFW cannot open: ask GLFW first, and say in
        # the one line why not.
        glfw.ERROR_REPORTING = 'ignore'
        opened = glfw.init()
        glfw.ERROR_REPORTING = 'warn'
        if not opened:
            reason = (glfw.get_error()[1] or b'').decode(errors='replace')
            print(f'viewer not opened: no display (DISPLAY={os.environ.get("DISPLAY", "")!r}): {reason}', flush=True)
            return 1
        description = load_description(options.robot_model)
        display = DisplayModel(description, options.model_error_scale)
        nq = display.model.nq
        state = np.memmap(options.state, dtype=np.float64, mode='r',
                          shape=(_state_size(nq, len(description.muscle_names)),))
        before = set(threading.enumerate())
        handle = mujoco.viewer.launch_passive(display.model, display.data, show_left_ui=False,
                                              show_right_ui=False)
        render_threads = set(threading.enumerate()) - before
    except Exception as error:   # no GL, no window: the sim runs on without its view
        print(f'viewer not opened: {type(error).__name__}: {error}'.replace('\n', ' '), flush=True)
        return 1
    # The frames are handed over from a thread of its own: a sync waits for MuJoCo's render thread, which a
    # software renderer starved by the graph may keep for seconds, and the main thread must stay free to
    # see a stop.
    frames = [0]
    camera = fit_camera(display.model, geom_points(display.model, geom_ends(display.model, display.data)), 'front')
    feeder = threading.Thread(target=_show, args=(display, handle, state, stop, frames, camera, mujoco),
                              name='viewer_feeder', daemon=True)
    feeder.start()
    while not stop.is_set() and feeder.is_alive() and os.getppid() == parent:
        stop.wait(0.1)
    stop.set()
    deadline = time.monotonic() + CLOSE_TIMEOUT
    feeder.join(CLOSE_TIMEOUT)
    closing = [threading.Thread(target=handle.close, daemon=True)]
    if not feeder.is_alive():            # (closing under a sync in progress would free what it uses)
        closing[0].start()
        for thread in closing + list(render_threads):
            thread.join(max(0.0, deadline - time.monotonic()))
    print(f'viewer closed after {frames[0]} frames', flush=True)
    if feeder.is_alive() or any(thread.is_alive() for thread in closing + list(render_threads)):
        # The render thread is still drawing: the interpreter's clean-up (GLFW's terminate at exit) would
        # pull the window from under it. The window goes with the process; nothing else is left to save.
        os._exit(0)
    return 0


def _show(display, handle, state, stop, frames, camera, mujoco) -> None:
    """Hand the sim's newest state to the viewer VIEWER_RATE_HZ times a second until stopped or the window
    is closed, counting them in ``frames[0]``."""
    model = display.model
    names = display.description.muscle_names
    with handle.lock():
        handle.cam.type = mujoco.mjtCamera.mjCAMERA_FREE
        handle.cam.lookat[:] = camera.lookat
        handle.cam.distance, handle.cam.azimuth, handle.cam.elevation = \
            camera.distance, camera.azimuth, camera.elevation
        handle.opt.sitegroup[:] = 0
        display.set_wire_width(camera, WINDOW_HEIGHT_PX)
    scale = display.scale
    legend = (f'blue {scale.low / KGF:.3g} kgf (T_bias), cyan, yellow, red {scale.high / KGF:.3g} kgf '
              '(load-cell limit)')
    print(f'viewer open: {len(names)} wires coloured by tension, {legend}', flush=True)
    period = 1.0 / VIEWER_RATE_HZ
    deadline = time.monotonic()
    while not stop.is_set() and handle.is_running():
        newest = _read_state(state, model.nq)
        if newest is not None:
            qpos, tension, sim_time = newest
            peak = int(np.argmax(tension))
            with handle.lock():
                display.set_qpos(qpos)
                display.set_tensions(names, tension)
                handle.set_texts((None, mujoco.mjtGridPos.mjGRID_TOPLEFT, 'sim time\npeak tension\nwires',
                                  f'{sim_time:.2f} s\n{tension[peak] / KGF:.1f} kgf  {names[peak]}\n{legend}'))
            handle.sync()
            frames[0] += 1
        deadline = max(deadline + period, time.monotonic())    # late: no catching up
        stop.wait(max(0.0, deadline - time.monotonic()))


if __name__ == '__main__':
    sys.exit(main())
