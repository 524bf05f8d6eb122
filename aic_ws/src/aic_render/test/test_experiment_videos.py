"""Every experiment file's video settings (``analysis.video``) are ones the renderer takes, and the paper's
arm raise and dangling are seen from the front and the side, as in its figures."""

from pathlib import Path

import pytest

from aic_analysis.experiment import load_experiment
from aic_render.video import still_moments
from aic_render.video_settings import DEFAULT_FPS, DEFAULT_SPEED, NoVideo, video_settings

ROOT = Path(__file__).resolve().parents[4]
FILES = (sorted((ROOT / 'config' / 'experiments').glob('*.yaml'))
         + sorted((ROOT / 'tests' / 'experiments').glob('*.yaml')))


@pytest.mark.parametrize('path', FILES, ids=lambda p: p.stem)
def test_the_file_s_video_settings_are_valid(path):
    experiment = load_experiment(path)
    settings = video_settings(experiment)
    assert settings['fps'] > 0 and settings['speed'] > 0
    # a still at the end of every step, where the summary takes its final error
    assert [t for _, t in still_moments(experiment)] == [p.rest_end for p in experiment.phases()]


def test_arm_raise_and_dangling_have_a_front_and_a_side_view():
    for name in ('arm_raise', 'dangling'):
        assert video_settings(load_experiment(ROOT / 'config' / 'experiments' / f'{name}.yaml'))['views'] == \
            ['front', 'side']
    elbow = video_settings(load_experiment(ROOT / 'config' / 'experiments' / 'elbow.yaml'))
    assert elbow == {'fps': DEFAULT_FPS, 'speed': DEFAULT_SPEED, 'views': None}   # the view: from the motion


def test_an_unknown_setting_is_refused_by_name(tmp_path):
    text = (ROOT / 'tests' / 'experiments' / 'short_elbow.yaml').read_text()
    path = tmp_path / 'bad.yaml'
    path.write_text(text.replace('analysis:\n', 'analysis:\n  video: {view: side}\n'))
    with pytest.raises(NoVideo, match=r"unknown keys \['view'\]"):
        video_settings(load_experiment(path))
