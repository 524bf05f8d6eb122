"""The settings of an experiment's video: frames a second, sim seconds a second of video and views (the
arguments, else the experiment file's ``analysis.video``, else the defaults here), the panels' size; and
``NoVideo``, the one line saying why no video was written."""

from .scene import VIEW_AZIMUTH_DEG

DEFAULT_FPS = 30
"""Frames a second of video: smooth for the experiments' moves (10-80 deg/s), and what every player plays."""

DEFAULT_SPEED = 1.0
"""Sim seconds a second of video: the motion as fast as it happened (the 14-minute dangling sets its own)."""

VIDEO_WIDTH = 1920
"""px: panels are as wide as this allows for the number of controllers, so the whole frame fits a 1080p
screen."""

MAX_PANEL = 480
"""px: the largest panel (square): 480 px draw the whole 1.6 m body at 4 mm a pixel."""

VIDEO_SETTINGS = ('views', 'speed', 'fps')
"""Keys an experiment file's ``analysis.video`` may set."""


class NoVideo(RuntimeError):
    """Why no video was written (one line)."""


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
