"""A short rendering from a short bag, through render_experiment as run_experiment calls it (its own
process, EGL): the video decodes with its frames and size, the drawing follows the recorded joint, each
wire shows its tension's colour where MuJoCo projects it, a frame whose sample was drawn is reused.

The bags are synthetic (written as the recorder writes them): the elbow flexes from 0 to -90 deg; in the
JAIC bag the triceps reads the load cell's limit and the flexors T_bias, in the MSC bag the reverse."""

import json
import math
import os
import subprocess
import sys
from pathlib import Path

import av
import mujoco
import numpy as np
import pytest
import yaml
from cdr_encoders import Encoders
from PIL import Image
from render_projection import camera_from_report, project, visible

from aic_analysis.experiment import load_experiment
from aic_bags.reader import read_bag
from aic_bags.writer import McapBagWriter
from aic_render.frames import CAPTION_HEIGHT, LEGEND_HEIGHT
from aic_render.scene import DisplayModel
from aic_tools.topics import TOPIC_TYPES
from kengoro_description import load_description

EXPERIMENT = {
    'name': 'render_test', 'robot_model': 'elbow', 'controllers': ['jaic', 'msc'], 'settle_time': 0.2,
    'target_period': 0.05,
    'motion': {'start': {'elbow_pitch': 0.0}, 'move_time': 1.0, 'rest_time': 0.6,
               'waypoints': [{'elbow_pitch': -90.0}]},
    'sim_parameters': {'model_error_scale': 1.0}}
TICK = 0.02
"""s between the synthetic bag's samples (50 Hz)."""
PANEL = 320
FPS = 10.0
MUSCLES = ['triceps_brachii', 'brachialis', 'biceps_brachii']
PULLING = {'jaic': 'triceps_brachii', 'msc': 'biceps_brachii'}
"""The wire that reads the load cell's limit in each bag; the others read T_bias."""


def write_bag(path: Path, experiment, description, pulling: str) -> None:
    module = description.module
    encoders = Encoders()
    bag = McapBagWriter(path)
    for topic in ('/muscle_states', '/ground_truth/joint_states'):
        bag.add_topic(topic, TOPIC_TYPES[topic])
    for k in range(int(round(experiment.duration / TICK)) + 1):
        t = k * TICK
        ns = round(t * 1e9)
        header = {'stamp': {'sec': ns // 10**9, 'nanosec': ns % 10**9}, 'frame_id': ''}
        angle = experiment.target_at([t])['elbow_pitch'][0]
        angle = 0.0 if math.isnan(angle) else float(angle)
        tension = [module.load_cell_limit if m == pulling else module.bias_tension for m in MUSCLES]
        bag.write('/muscle_states', encoders.encode(TOPIC_TYPES['/muscle_states'], {
            'header': header, 'name': MUSCLES, 'length': [0.1] * 3, 'velocity': [0.0] * 3, 'tension': tension,
            'temperature': [25.0] * 3, 'current': [0.0] * 3}), 1000 + k)
        bag.write('/ground_truth/joint_states', encoders.encode(TOPIC_TYPES['/ground_truth/joint_states'], {
            'header': header, 'name': ['elbow_pitch'], 'position': [angle], 'velocity': [0.0], 'effort': []}),
            1000 + k)
    bag.close()


def render(results: Path, *arguments) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, '-m', 'aic_render.cli', '--results', str(results), *arguments],
                          capture_output=True, text=True, timeout=300)


@pytest.fixture(scope='module')
def rendered(tmp_path_factory):
    results = tmp_path_factory.mktemp('render')
    (results / 'experiment.yaml').write_text(yaml.safe_dump(EXPERIMENT))
    experiment = load_experiment(results / 'experiment.yaml')
    description = load_description('elbow')
    for controller, muscle in PULLING.items():
        write_bag(results / f'{controller}.mcap', experiment, description, muscle)
    done = render(results, '--fps', str(FPS), '--panel-size', str(PANEL))
    assert done.returncode == 0, done.stdout + done.stderr
    report = json.loads((results / 'video.json').read_text())
    return results, experiment, description, report, done.stdout


def decoded_frames(path: Path) -> list:
    with av.open(str(path)) as container:
        return [frame.to_ndarray(format='rgb24') for frame in container.decode(video=0)]


def posed(description, bag_path: Path, t: float) -> DisplayModel:
    """The display model at the recorded sample of sim time ``t`` (as the video draws it)."""
    truth = read_bag(bag_path)['/ground_truth/joint_states']
    row = int(np.searchsorted(truth.t, t + 1e-9, side='right')) - 1
    display = DisplayModel(description, 1.0)
    display.set_joints(truth.names, truth.fields['position'][row])
    return display


def test_the_video_decodes_with_a_frame_per_tenth_of_a_second_and_two_panels(rendered):
    results, experiment, _, report, stdout = rendered
    frames = decoded_frames(results / 'render_test.mp4')
    # 1.8 s of sim time at 10 frames a second: 0.0, 0.1, ..., 1.8.
    assert len(frames) == 19 == report['frames']
    assert {f.shape for f in frames} == {(CAPTION_HEIGHT + PANEL + LEGEND_HEIGHT, 2 * PANEL, 3)}
    assert report['views'] == ['side']        # an elbow flexion is seen from the side
    assert 'render_test.mp4 (19 frames' in stdout and 'wall time' in stdout


def test_the_forearm_is_drawn_where_the_recorded_joint_puts_it(rendered):
    """Frames differ as the joint moves and only then; the hand's sphere is where MuJoCo projects it at
    the frame's recorded angle (0 deg in the first frame, -90 deg in the last) and not where it was."""
    results, experiment, description, report, _ = rendered
    frames = decoded_frames(results / 'render_test.mp4')
    x0, y0 = report['panels']['jaic']['side']

    def panel(k):
        return frames[k][y0:y0 + PANEL, x0:x0 + PANEL].astype(int)

    changed = [int(np.sum(np.abs(panel(k + 1) - panel(k)).max(axis=2) > 60)) for k in range(len(frames) - 1)]
    moving = [c for k, c in enumerate(changed) if 0.2 < k / FPS and (k + 1) / FPS <= 1.2]
    still = [c for k, c in enumerate(changed) if (k + 1) / FPS <= 0.2 or k / FPS >= 1.2]
    assert min(moving) > 100, changed        # 9 deg of forearm a frame
    assert max(still) < 10, changed           # the same posture and tensions: the same picture

    camera = camera_from_report(report['cameras']['side'])
    hand = {}
    for k, t in ((0, 0.0), (len(frames) - 1, 1.8)):
        display = posed(description, results / 'jaic.mcap', t)
        model, data = display.model, display.data
        spheres = [g for g in range(model.ngeom) if model.geom_type[g] == mujoco.mjtGeom.mjGEOM_SPHERE
                   and model.geom_bodyid[g] == model.body('forearm').id]
        assert len(spheres) == 1
        hand[k] = project(model, data, camera, PANEL, PANEL, data.geom_xpos[spheres[0]])[0]
    first, last = 0, len(frames) - 1
    assert np.linalg.norm(hand[first] - hand[last]) > 50     # the hand moved across the panel
    for k in (first, last):
        for frame in (first, last):
            column, row = np.floor(hand[k]).astype(int)
            grey = panel(frame)[row - 1:row + 2, column - 1:column + 2].mean()
            # The bones are white (0.9) lit from the camera; the background is below 0.45.
            assert (grey > 170) == (frame == k), (k, frame, grey)


def test_each_wire_shows_its_tension_on_the_scale_where_it_is_drawn(rendered):
    """In the still at the step's end, the pixels on each wire's path (MuJoCo's projection of it, where no
    geom hides it) are red (the scale's top, the load cell's limit) for the wire at the limit and blue (its
    bottom, T_bias) for the wires at T_bias, in each controller's own panel."""
    results, experiment, description, report, _ = rendered
    assert [s['label'] for s in report['stills']] == ['step 1']
    still = report['stills'][0]
    assert Path(still['file']).name == 'render_test_1_step-1.png'
    assert still['time'] == pytest.approx(experiment.phases()[0].rest_end)
    image = np.asarray(Image.open(still['file']).convert('RGB')).astype(int)
    camera = camera_from_report(report['cameras']['side'])
    for controller, pulling in PULLING.items():
        display = posed(description, results / f'{controller}.mcap', still['time'])
        x0, y0 = report['panels'][controller]['side']
        for muscle in MUSCLES:
            path = display.tendon_path(muscle)
            points = np.concatenate([a + np.linspace(0.05, 0.95, 40)[:, None] * (b - a)
                                     for a, b in zip(path, path[1:])])
            points = points[visible(display.model, display.data, camera, points)]
            pixels = np.floor(project(display.model, display.data, camera, PANEL, PANEL, points)).astype(int)
            inside = np.all((pixels >= 1) & (pixels < PANEL - 1), axis=1)
            pixels = np.unique(pixels[inside], axis=0)
            assert len(pixels) >= 5, (controller, muscle)
            colour = np.median(image[y0 + pixels[:, 1], x0 + pixels[:, 0]], axis=0)
            red, green, blue = colour
            if muscle == pulling:
                # The scale's top is (255, 0, 0); the wire's shading only darkens it.
                assert red > 180 and green < 60 and blue < 60, (controller, muscle, colour)
            else:
                # Its bottom is (38, 102, 255).
                assert blue > 180 and red < 80 and green < 140, (controller, muscle, colour)


def test_frames_of_a_sample_already_drawn_are_reused(tmp_path, rendered):
    """At 25 frames a second of a 50 Hz recording every frame has a sample of its own; at 100 frames a
    second two frames share each sample, and the still at the end falls on the last frame's sample."""
    results = rendered[0]
    for name in ('experiment.yaml', 'jaic.mcap', 'msc.mcap'):
        os.symlink(results / name, tmp_path / name)
    done = render(tmp_path, '--fps', '100', '--panel-size', '64', '--controllers', 'jaic')
    assert done.returncode == 0, done.stderr
    report = json.loads((tmp_path / 'video.json').read_text())
    # 181 frames (0 .. 1.8 s every 10 ms) over 91 samples (every 20 ms); one panel each, and the still.
    assert report['frames'] == 181
    assert report['renders'] == 91
    assert report['reused'] == 181 + 1 - 91
