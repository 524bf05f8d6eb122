"""An experiment's video and stills, rendered offscreen from the bags of its run. No rclpy.

For every controller with a bag in the results directory: the actual robot as it moved
(/ground_truth/joint_states), each wire coloured by its load-cell tension (/muscle_states) on one scale from
T_bias to the load cell's limit (``colours``), one panel per controller side by side, all at the same sim
time, one row per view. Above each column a caption: the controller, the sim time, the peak tension of that
moment and its muscle; below the panels the legend of the scale and the step the experiment is in. Writes:

- ``<results>/<name>.mp4``: H.264, ``fps`` frames a second of video, ``speed`` s of sim time a second, from
  sim time 0 to the experiment's end;
- ``<results>/stills/<name>_<k>_<step>.png``: the same picture at the end of each step (``Phase.rest_end``,
  where the summary takes each step's final error: the elbow's steps, the top of the arm raise, each
  pull-up's top), named as the summary names the step;
- ``<results>/video.json``: what was drawn (cameras, panels) and the wall time it took.

A frame shows the newest recorded sample at or before its sim time, as the analysis reads the bags; a panel
whose sample is the one it drew last (a recording sparser than the frames, a run that ended early, a still on
a frame's sample) is reused, not rendered again. The settings come from the experiment file's
``analysis.video`` (``views``, ``speed``, ``fps``), else the defaults (``video_settings``); without ``views``
the one view that faces the plane of the motion (``scene.view_facing_motion``).

Here the rendering itself: the frames' sim times, the stills' moments, MuJoCo's offscreen renderer and the
loop that draws the panels and writes the video, the stills and video.json. The recordings it draws are
``tracks``', the frame around the panels ``frames``', the encoding ``video_writer``'s."""

import json
import math
import os
import re
import time
from pathlib import Path

import numpy as np
from PIL import Image

from aic_common.constants import KGF
from kengoro_description import load_description

from .frames import Frames
from .scene import DisplayModel, fit_camera, moving_points, view_facing_motion
from .tracks import camera_postures, read_tracks
from .video_settings import NoVideo, panel_size, video_settings
from .video_writer import VideoWriter

PROGRESS_PERIOD = 10.0
"""Wall seconds between progress lines."""


def frame_times(duration: float, fps: float, speed: float) -> np.ndarray:
    """Sim times (s) of the video's frames: every ``speed / fps`` s from 0 to ``duration``, both included
    when the last falls on it."""
    count = int(math.floor(duration * fps / speed + 1e-9)) + 1
    return np.arange(count) * (speed / fps)


def still_moments(experiment) -> list:
    """(step name, sim time s) of each still: the end of each step, named as the summary names it."""
    return [(label, phase.rest_end) for label, phase in zip(experiment.step_labels(), experiment.phases())]


def slug(text: str) -> str:
    return re.sub(r'[^a-z0-9]+', '-', text.lower()).strip('-') or 'step'


def open_renderer(model, size: int):
    """MuJoCo's offscreen renderer, or NoVideo saying why it could not start."""
    import mujoco
    try:
        return mujoco.Renderer(model, size, size)
    except Exception as error:   # the GL back-ends raise ImportError, RuntimeError, OpenGL and EGL errors
        raise NoVideo(f'offscreen rendering could not start (MUJOCO_GL={os.environ.get("MUJOCO_GL", "")!r}): '
                      f'{type(error).__name__}: {error}'.replace('\n', ' ')) from error


def clear_outputs(results_dir: Path, name: str) -> None:
    """The video, stills and report of an earlier rendering: a run that gets no video keeps none of the
    last one's."""
    for path in [results_dir / f'{name}.mp4', results_dir / 'video.json',
                 *sorted((results_dir / 'stills').glob(f'{name}_*.png'))]:
        path.unlink(missing_ok=True)


def render_experiment(experiment, results_dir, controllers=None, fps=None, speed=None, views=None,
                      panel=None, progress=print) -> dict:
    """Render ``experiment``'s video and stills from the bags in ``results_dir`` (module docstring); returns
    the report also written to video.json. Raises NoVideo with the reason when nothing could be written."""
    started = time.monotonic()
    results_dir = Path(results_dir).resolve()
    settings = video_settings(experiment, fps, speed, views)
    try:
        import av  # noqa: F401  (the writer, checked before anything is drawn)
    except ImportError as error:
        raise NoVideo(f'the video writer PyAV (av) is not installed ({error}): run make setup') from error
    clear_outputs(results_dir, experiment.name)
    description = load_description(experiment.robot_model)
    controllers = list(controllers or experiment.controllers)
    tracks = read_tracks(results_dir, controllers, experiment.duration)
    panel = int(panel or panel_size(len(tracks)))
    if panel < 16 or panel % 2:
        raise NoVideo(f'the panel size must be an even number of pixels, at least 16 (H.264), not {panel}')
    display = DisplayModel(description, experiment.sim_parameters.get('model_error_scale'), max_image_size=panel)
    renderer = open_renderer(display.model, panel)
    try:
        return _render(experiment, results_dir, tracks, display, renderer, settings, panel, progress, started)
    finally:
        renderer.close()


def _render(experiment, results_dir, tracks, display, renderer, settings, panel, progress, started) -> dict:
    moving = moving_points(display, camera_postures(tracks))
    views = settings['views'] or [view_facing_motion(moving)]
    cameras = {view: fit_camera(display.model, moving, view) for view in views}
    frames = Frames(experiment, tracks, views, panel, display.scale)
    muscle_names = [track.states.names for track in tracks]
    cache = [None] * len(tracks)          # per track: (sample rows, [image per view])
    counts = {'renders': 0, 'reused': 0, 'render_s': 0.0}

    def panels_at(t):
        images, peaks = [], []
        for k, track in enumerate(tracks):
            rows = track.sample(t)
            tension = track.states.fields['tension'][rows[1]]
            muscle = int(np.nanargmax(tension))
            peaks.append((tension[muscle] / KGF, muscle_names[k][muscle]))
            if cache[k] is not None and cache[k][0] == rows:
                counts['reused'] += len(views)
                images.append(cache[k][1])
                continue
            display.set_joints(track.truth.names, track.truth.fields['position'][rows[0]])
            display.set_tensions(muscle_names[k], tension)
            drawn = []
            for view in views:
                display.set_wire_width(cameras[view], panel)
                begin = time.monotonic()
                renderer.update_scene(display.data, cameras[view], display.option)
                drawn.append(renderer.render())
                counts['render_s'] += time.monotonic() - begin
            counts['renders'] += len(views)
            cache[k] = (rows, drawn)
            images.append(drawn)
        return images, peaks

    times = frame_times(experiment.duration, settings['fps'], settings['speed'])
    moments = still_moments(experiment)
    # Frames and stills in sim-time order, so that a still on a frame's sample reuses its panels.
    events = sorted([(t, 0, k) for k, t in enumerate(times)] + [(t, 1, k) for k, (_, t) in enumerate(moments)])
    video_path = results_dir / f'{experiment.name}.mp4'
    stills_dir = results_dir / 'stills'
    stills_dir.mkdir(exist_ok=True)
    writer = VideoWriter(video_path, frames.width, frames.height, settings['fps'])
    stills, encode_s, last_report = [], 0.0, time.monotonic()
    digits = len(str(len(moments)))
    try:
        for t, kind, k in events:
            frame = frames.compose(t, *panels_at(t))
            if kind == 0:
                begin = time.monotonic()
                writer.write(frame)
                encode_s += time.monotonic() - begin
            else:
                label = moments[k][0]
                path = stills_dir / f'{experiment.name}_{k + 1:0{digits}d}_{slug(label)}.png'
                Image.fromarray(frame).save(path)
                stills.append({'file': str(path), 'label': label, 'time': float(t)})
            if time.monotonic() - last_report > PROGRESS_PERIOD:
                last_report = time.monotonic()
                progress(f'[video] {writer.frames}/{len(times)} frames, {last_report - started:.0f} s')
        begin = time.monotonic()
        writer.close()
        encode_s += time.monotonic() - begin
    except BaseException:
        writer.abandon()
        raise
    report = {
        'video': str(video_path), 'frames': writer.frames, 'fps': settings['fps'], 'speed': settings['speed'],
        'width': frames.width, 'height': frames.height, 'panel_px': panel,
        'controllers': [track.controller for track in tracks], 'views': views,
        'cameras': {view: {'lookat': [float(v) for v in c.lookat], 'distance': float(c.distance),
                           'azimuth': float(c.azimuth), 'elevation': float(c.elevation)}
                    for view, c in cameras.items()},
        'panels': {track.controller: {view: list(frames.origin(column, row)) for row, view in enumerate(views)}
                   for column, track in enumerate(tracks)},
        'renders': counts['renders'], 'reused': counts['reused'], 'stills': stills,
        'render_time_s': counts['render_s'], 'encode_time_s': encode_s,
        'wall_time_s': time.monotonic() - started}
    (results_dir / 'video.json').write_text(json.dumps(report, indent=2) + '\n')
    return report


def report_line(report: dict) -> str:
    """The one line a run prints about its video."""
    return (f'video: {report["video"]} ({report["frames"]} frames of {report["width"]}x{report["height"]}, '
            f'{len(report["controllers"])} controllers x {len(report["views"])} views; {report["renders"]} '
            f'panels rendered, {report["reused"]} reused), {len(report["stills"])} stills in '
            f'{Path(report["video"]).parent / "stills"}; {report["wall_time_s"]:.1f} s wall time')
