"""The sim's live view: MuJoCo's passive viewer on the actual robot, every wire coloured by its load-cell
tension on the videos' scale. No rclpy: the sim node hands over a snapshot function and its log.

Off the tick path: the viewer has a model and data of its own (``scene.DisplayModel``, the sim's MJCF) and
runs in threads of its own, MuJoCo's render loop and a loop that VIEWER_RATE_HZ times a second takes a
snapshot of the sim (a copy of its qpos and tensions, made under the sim's lock in microseconds), poses the
display model and hands it to the viewer. A tick never waits for a frame. Closing the window ends the view,
not the sim. Where no window can open (no display), one warning says so and the sim runs on."""

import os
import threading
import time

import numpy as np
from aic_common.constants import KGF

VIEWER_RATE_HZ = 30.0
"""Snapshots a second handed to the viewer: smooth motion on a screen; more only takes CPU from the graph."""

WINDOW_HEIGHT_PX = 720
"""px: the window height the wires' drawn width is set for (as in the videos, at the first camera)."""

CLOSE_TIMEOUT = 5.0
"""s: the longest a stop waits for the viewer's threads."""


class LiveViewer:
    """The passive viewer of the actual robot of ``description`` (``model_error_scale`` as the sim's).
    ``snapshot()`` returns (qpos, load-cell tensions N in the description's muscle order, sim time s);
    ``info`` and ``warning`` take a line of log."""

    def __init__(self, description, model_error_scale, snapshot, info, warning):
        self._description = description
        self._model_error_scale = model_error_scale
        self._snapshot = snapshot
        self._info, self._warning = info, warning
        self._stop = threading.Event()
        self._thread = None
        self.frames = 0
        """Snapshots handed to the viewer."""
        self.opened = threading.Event()

    def start(self) -> None:
        self._thread = threading.Thread(target=self._run, name='tension_viewer', daemon=True)
        self._thread.start()

    def stop(self) -> None:
        """Close the window (if open) and wait for the viewer's threads."""
        self._stop.set()
        if self._thread is not None:
            self._thread.join(CLOSE_TIMEOUT)

    def _run(self) -> None:
        try:
            import glfw
            import mujoco
            import mujoco.viewer
            from .scene import DisplayModel, fit_camera, geom_ends
            # The passive viewer waits forever for a window that GLFW cannot open: ask GLFW first.
            if not glfw.init():
                self._warning(f'viewer not opened: no display (DISPLAY={os.environ.get("DISPLAY", "")!r})')
                return
            display = DisplayModel(self._description, self._model_error_scale)
            before = set(threading.enumerate())
            handle = mujoco.viewer.launch_passive(display.model, display.data, show_left_ui=False,
                                                  show_right_ui=False)
            render_threads = set(threading.enumerate()) - before - {threading.current_thread()}
        except Exception as error:   # no GL, no window: the sim runs on without its view
            self._warning(f'viewer not opened: {type(error).__name__}: {error}')
            return
        try:
            self._show(display, handle, mujoco, fit_camera, geom_ends)
        finally:
            handle.close()
            for thread in render_threads:    # its GL context must be gone before the process exits
                thread.join(CLOSE_TIMEOUT)
            self._info(f'viewer closed after {self.frames} frames')

    def _show(self, display, handle, mujoco, fit_camera, geom_ends) -> None:
        model, data = display.model, display.data
        ends = geom_ends(model, data).reshape(-1, 3)
        reach = np.repeat(model.geom_size[:, 0], 2)[:, None]
        camera = fit_camera(model, (ends - reach).min(axis=0), (ends + reach).max(axis=0), 'front')
        with handle.lock():
            handle.cam.type = mujoco.mjtCamera.mjCAMERA_FREE
            handle.cam.lookat[:] = camera.lookat
            handle.cam.distance, handle.cam.azimuth, handle.cam.elevation = \
                camera.distance, camera.azimuth, camera.elevation
            handle.opt.sitegroup[:] = 0
            display.set_wire_width(camera, WINDOW_HEIGHT_PX)
        names = self._description.muscle_names
        scale = display.scale
        legend = (f'blue {scale.low / KGF:.3g} kgf (T_bias), cyan, yellow, '
                  f'red {scale.high / KGF:.3g} kgf (load-cell limit)')
        self.opened.set()
        self._info(f'viewer open: {len(names)} wires coloured by tension, {legend}')
        period = 1.0 / VIEWER_RATE_HZ
        deadline = time.monotonic()
        while not self._stop.is_set() and handle.is_running():
            qpos, tension, sim_time = self._snapshot()
            peak = int(np.argmax(tension))
            with handle.lock():
                display.set_qpos(qpos)
                display.set_tensions(names, tension)
                handle.set_texts((None, mujoco.mjtGridPos.mjGRID_TOPLEFT, 'sim time\npeak tension\nwires',
                                  f'{sim_time:.2f} s\n{tension[peak] / KGF:.1f} kgf  {names[peak]}\n{legend}'))
            handle.sync()
            self.frames += 1
            deadline = max(deadline + period, time.monotonic())    # late: no catching up
            self._stop.wait(max(0.0, deadline - time.monotonic()))
