"""The recordings a video draws: per controller with a bag, its ground truth and muscle states
(``aic_bags.reader``, only those two topics), cut at the experiment's end; and the postures the cameras are
fitted over."""

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from aic_bags.reader import read_bag

from .video_settings import NoVideo

TRUTH, STATES = '/ground_truth/joint_states', '/muscle_states'

CAMERA_SAMPLES = 60
"""Postures per recording the camera is fitted over (evenly spaced in the run): enough to find the extremes
of a move; fitting over every tick would cost as much as the video."""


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
