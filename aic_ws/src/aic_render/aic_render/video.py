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
``analysis.video`` (``views``, ``speed``, ``fps``), else the defaults below; without ``views`` the one view
that faces the plane of the motion (``scene.view_facing_motion``)."""

import json
import math
import os
import re
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from PIL import Image, ImageDraw, ImageFont
from aic_common.constants import KGF
from kengoro_description import load_description

from aic_analysis.bag import read_bag

from .scene import VIEW_AZIMUTH_DEG, DisplayModel, fit_camera, moving_points, view_facing_motion

TRUTH, STATES = '/ground_truth/joint_states', '/muscle_states'

DEFAULT_FPS = 30
"""Frames a second of video: smooth for the experiments' moves (10-80 deg/s), and what every player plays."""

DEFAULT_SPEED = 1.0
"""Sim seconds a second of video: the motion as fast as it happened (the 14-minute dangling sets its own)."""

VIDEO_WIDTH = 1920
"""px: panels are as wide as this allows for the number of controllers, so the whole frame fits a 1080p
screen."""

MAX_PANEL = 480
"""px: the largest panel (square): 480 px draw the whole 1.6 m body at 4 mm a pixel."""

CAPTION_HEIGHT = 44
LEGEND_HEIGHT = 56
"""px: the caption strip above the panels (two lines per controller) and the legend strip below them."""

CAMERA_SAMPLES = 60
"""Postures per recording the camera is fitted over (evenly spaced in the run): enough to find the extremes
of a move; fitting over every tick would cost as much as the video."""

PROGRESS_PERIOD = 10.0
"""Wall seconds between progress lines."""

VIDEO_SETTINGS = ('views', 'speed', 'fps')
"""Keys an experiment file's ``analysis.video`` may set."""

_TEXT = (235, 235, 235)
_DIM = (150, 150, 150)
_STRIP = (24, 24, 28)


class NoVideo(RuntimeError):
    """Why no video was written (one line)."""


@dataclass
class Track:
    """One controller's recording: its ground truth and muscle states, cut at the experiment's end."""

    controller: str
    truth: object
    states: object

    def sample(self, t: float) -> tuple:
        """(ground-truth row, muscle-state row) of the newest samples at or before sim time ``t`` (s); the
        first ones before them."""
        return (max(0, int(np.searchsorted(self.truth.t, t + 1e-9, side='right')) - 1),
                max(0, int(np.searchsorted(self.states.t, t + 1e-9, side='right')) - 1))

    @property
    def end(self) -> float:
        return float(min(self.truth.t[-1], self.states.t[-1]))


def frame_times(duration: float, fps: float, speed: float) -> np.ndarray:
    """Sim times (s) of the video's frames: every ``speed / fps`` s from 0 to ``duration``, both included
    when the last falls on it."""
    count = int(math.floor(duration * fps / speed + 1e-9)) + 1
    return np.arange(count) * (speed / fps)


def still_moments(experiment) -> list:
    """(step name, sim time s) of each still: the end of each step, named as the summary names it."""
    return [(label, phase.rest_end) for label, phase in zip(experiment.step_labels(), experiment.phases())]


def video_settings(experiment, fps=None, speed=None, views=None) -> dict:
    """fps, speed and views: the arguments, else the experiment file's ``analysis.video``, else the
    defaults (views None: chosen from the motion)."""
    own = dict(experiment.analysis.get('video') or {})
    unknown = sorted(set(own) - set(VIDEO_SETTINGS))
    if unknown:
        raise NoVideo(f'analysis.video of {experiment.name} has unknown keys {unknown}; known: '
                      f'{", ".join(VIDEO_SETTINGS)}')
    result = {'fps': float(fps or own.get('fps', DEFAULT_FPS)),
              'speed': float(speed or own.get('speed', DEFAULT_SPEED)),
              'views': list(views or own.get('views') or []) or None}
    if not (result['fps'] > 0 and result['speed'] > 0):
        raise NoVideo(f'fps and speed must be > 0, got {result["fps"]} and {result["speed"]}')
    for view in result['views'] or []:
        if view not in VIEW_AZIMUTH_DEG:
            raise NoVideo(f'unknown view {view!r}; views: {", ".join(VIEW_AZIMUTH_DEG)}')
    return result


def panel_size(columns: int) -> int:
    """The panels' side (px, a multiple of 16 for the encoder): as wide as VIDEO_WIDTH allows, at most
    MAX_PANEL."""
    return max(16, min(MAX_PANEL, VIDEO_WIDTH // max(1, columns)) // 16 * 16)


def slug(text: str) -> str:
    return re.sub(r'[^a-z0-9]+', '-', text.lower()).strip('-') or 'step'


def _font(size: int):
    return ImageFont.load_default(size=size)


class Frames:
    """Composes a frame: the panels' images, the captions above them, the legend below."""

    def __init__(self, experiment, tracks, views, panel: int, scale):
        self.experiment, self.tracks, self.views, self.panel = experiment, tracks, views, panel
        self.width = panel * len(tracks)
        self.height = CAPTION_HEIGHT + panel * len(views) + LEGEND_HEIGHT
        self.frame = np.zeros((self.height, self.width, 3), dtype=np.uint8)
        self._big, self._small = _font(16), _font(13)
        self._legend = self._legend_strip(scale)
        self._view_labels = {view: self._label(view) for view in views} if len(views) > 1 else {}
        self._phases = list(zip(experiment.step_labels(), experiment.phases()))

    def origin(self, column: int, row: int) -> tuple:
        """(x, y) px of a panel's top-left corner in the frame."""
        return column * self.panel, CAPTION_HEIGHT + row * self.panel

    def compose(self, t: float, panels: list, peaks: list) -> np.ndarray:
        """The frame at sim time ``t`` (s): ``panels[column][row]`` images, ``peaks[column]`` (kgf, muscle)."""
        for column, images in enumerate(panels):
            for row, image in enumerate(images):
                x, y = self.origin(column, row)
                self.frame[y:y + self.panel, x:x + self.panel] = image
                label = self._view_labels.get(self.views[row])
                if label is not None:
                    self.frame[y + 4:y + 4 + label.shape[0], x + 4:x + 4 + label.shape[1]] = label
        self.frame[:CAPTION_HEIGHT] = self._captions(t, peaks)
        self.frame[-LEGEND_HEIGHT:] = self._bottom(t)
        return self.frame

    def _captions(self, t, peaks) -> np.ndarray:
        strip = Image.new('RGB', (self.width, CAPTION_HEIGHT), _STRIP)
        draw = ImageDraw.Draw(strip)
        for column, (track, (kgf, muscle)) in enumerate(zip(self.tracks, peaks)):
            x = column * self.panel + 8
            ended = f'   (run ended at {track.end:.2f} s)' if t > track.end + 1e-9 else ''
            draw.text((x, 4), f'{track.controller.upper()}   t = {t:.2f} s{ended}', font=self._big, fill=_TEXT)
            draw.text((x, 24), f'peak {kgf:.1f} kgf  {muscle}', font=self._small, fill=_DIM)
        return np.asarray(strip)

    def _bottom(self, t) -> np.ndarray:
        strip = self._legend.copy()
        draw = ImageDraw.Draw(strip)
        draw.text((8, 8), f'{self.experiment.name}', font=self._big, fill=_TEXT)
        draw.text((8, 30), self.step_text(t), font=self._small, fill=_DIM)
        return np.asarray(strip)

    def step_text(self, t: float) -> str:
        """What the experiment does at sim time ``t``: settling, or the step and whether it moves or holds."""
        for label, phase in self._phases:
            if phase.move_start <= t < phase.move_end:
                return f'{label}: moving'
            if phase.move_end <= t <= phase.rest_end + 1e-9:
                return f'{label}: holding'
        return 'settling (no target yet)' if t < self.experiment.settle_time else ''

    def _legend_strip(self, scale):
        """The bottom strip without its text: the colour bar of the scale, its ticks (kgf) and title."""
        strip = Image.new('RGB', (self.width, LEGEND_HEIGHT), _STRIP)
        draw = ImageDraw.Draw(strip)
        bar_width = max(160, min(520, self.width - 330))
        x0, y0, height = self.width - bar_width - 24, 18, 12
        strip.paste(Image.fromarray(np.repeat(scale.rgb8(np.linspace(scale.low, scale.high, bar_width))[None],
                                                    height, axis=0)), (x0, y0))
        title = 'wire tension, kgf (load cell)'
        draw.text((x0 + (bar_width - draw.textlength(title, font=self._small)) / 2, 2), title, font=self._small,
                  fill=_DIM)
        low, high = scale.low / KGF, scale.high / KGF
        labels = [(low, f'{low:.3g} T_bias'), (high, f'{high:.3g} limit')]
        labels += [(v, f'{v}') for v in range(10, int(high) + 1, 10)]
        placed = []
        for value, text in labels:
            x = x0 + (value - low) / (high - low) * (bar_width - 1)
            width = draw.textlength(text, font=self._small)
            left = min(max(x - width / 2, x0), x0 + bar_width - width)
            if any(left < right + 8 and other < left + width + 8 for other, right in placed):
                continue                                  # would overlap a label already there
            placed.append((left, left + width))
            draw.line([(x, y0 + height), (x, y0 + height + 3)], fill=_TEXT)
            draw.text((left, y0 + height + 4), text, font=self._small, fill=_TEXT)
        return strip

    def _label(self, text: str) -> np.ndarray:
        width = int(ImageDraw.Draw(Image.new('RGB', (1, 1))).textlength(text, font=self._small)) + 10
        label = Image.new('RGB', (width, 18), _STRIP)
        ImageDraw.Draw(label).text((5, 2), text, font=self._small, fill=_TEXT)
        return np.asarray(label)


class VideoWriter:
    """H.264 in MP4 (yuv420p, what browsers and players take) through PyAV, written to a temporary file and
    moved into place when complete."""

    CRF = '20'
    """x264's constant quality: 20 keeps the thin wires' colours without visible blocks."""

    def __init__(self, path: Path, width: int, height: int, fps: float):
        import av
        from fractions import Fraction
        self.path = Path(path)
        self._partial = self.path.with_name(f'.{self.path.name}.partial')
        self._container = av.open(str(self._partial), 'w', format='mp4',
                                  options={'movflags': '+faststart'})
        self._stream = self._container.add_stream('libx264', rate=Fraction(fps).limit_denominator(1000))
        self._stream.width, self._stream.height = width, height
        self._stream.pix_fmt = 'yuv420p'
        self._stream.options = {'crf': self.CRF, 'preset': 'veryfast'}
        self._frame_type = av.VideoFrame
        self.frames = 0

    def write(self, image: np.ndarray) -> None:
        frame = self._frame_type.from_ndarray(image, format='rgb24')
        self._container.mux(self._stream.encode(frame))
        self.frames += 1

    def close(self) -> None:
        self._container.mux(self._stream.encode(None))
        self._container.close()
        os.replace(self._partial, self.path)

    def abandon(self) -> None:
        try:
            self._container.close()
        finally:
            self._partial.unlink(missing_ok=True)


def open_renderer(model, size: int):
    """MuJoCo's offscreen renderer, or NoVideo saying why it could not start."""
    import mujoco
    try:
        return mujoco.Renderer(model, size, size)
    except Exception as error:   # the GL back-ends raise ImportError, RuntimeError, OpenGL and EGL errors
        raise NoVideo(f'offscreen rendering could not start (MUJOCO_GL={os.environ.get("MUJOCO_GL", "")!r}): '
                      f'{type(error).__name__}: {error}'.replace('\n', ' ')) from error


def read_tracks(results_dir: Path, controllers, duration: float) -> list:
    tracks = []
    for controller in controllers:
        path = results_dir / f'{controller}.mcap'
        if not path.is_file():
            continue
        bag = read_bag(path, topics=(TRUTH, STATES)).until(duration)
        if bag.has(TRUTH) and bag.has(STATES):
            tracks.append(Track(controller, bag[TRUTH], bag[STATES]))
    if not tracks:
        raise NoVideo(f'no bag in {results_dir} has {TRUTH} and {STATES} (of {", ".join(controllers)})')
    return tracks


def camera_postures(tracks) -> list:
    """(joint names, angles) at CAMERA_SAMPLES evenly spaced samples of each recording."""
    postures = []
    for track in tracks:
        rows = np.unique(np.linspace(0, len(track.truth) - 1, CAMERA_SAMPLES).round().astype(int))
        postures += [(track.truth.names, track.truth.fields['position'][row]) for row in rows]
    return postures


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
