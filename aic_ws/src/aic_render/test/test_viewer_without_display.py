"""The live viewer where no window can open: its process says why in one warning and ends; the sim's side
stops cleanly and leaves no state file."""

from pathlib import Path

import numpy as np

from aic_render.viewer import LiveViewer
from kengoro_description import load_description


def test_without_a_display_the_viewer_says_why_and_ends(monkeypatch):
    monkeypatch.delenv('DISPLAY', raising=False)
    monkeypatch.delenv('WAYLAND_DISPLAY', raising=False)
    description = load_description('elbow')
    infos, warnings = [], []
    viewer = LiveViewer('elbow', 1.0, 1, len(description.muscle_names),
                        lambda: (np.zeros(1), np.zeros(3), 0.0), infos.append, warnings.append)
    viewer.start()
    state_file = Path(viewer._path)
    assert viewer.wait(120.0) == 1          # it ends by itself
    viewer.stop()
    assert len(warnings) == 1 and warnings[0].startswith("viewer not opened: no display (DISPLAY=''): "), warnings
    assert infos == []
    assert not state_file.exists()
