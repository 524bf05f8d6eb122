"""run_experiment's video step where rendering cannot start: the run goes on, one line says why, and no
video of an earlier run is left to be taken for this one's."""

import shutil
from pathlib import Path

from synthetic import write_synthetic_bag

from aic_analysis.experiment import load_experiment
from aic_experiments.experiment_runner import write_video

SHORT_ELBOW = Path(__file__).resolve().parents[4] / 'tests' / 'experiments' / 'short_elbow.yaml'


def test_where_rendering_cannot_start_one_line_says_why(tmp_path, monkeypatch, capfd):
    shutil.copy(SHORT_ELBOW, tmp_path / 'experiment.yaml')
    write_synthetic_bag(tmp_path / 'jaic.mcap', load_experiment(SHORT_ELBOW))
    (tmp_path / 'short_elbow.mp4').write_bytes(b'the video of an earlier run')
    # EGL asked for, PyOpenGL set to another platform: MuJoCo's EGL back-end refuses to load.
    monkeypatch.setenv('MUJOCO_GL', 'egl')
    monkeypatch.setenv('PYOPENGL_PLATFORM', 'glx')
    status = write_video(tmp_path, ['jaic'])
    out, err = capfd.readouterr()
    assert status == 1
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("no video: offscreen rendering could not start (MUJOCO_GL='egl'): ImportError"), lines
    assert not (tmp_path / 'short_elbow.mp4').exists()
    assert not list(tmp_path.glob('*.mp4*')) and not (tmp_path / 'video.json').exists()
