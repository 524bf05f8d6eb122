"""The live viewer where no window can open: one warning says why, and nothing is taken from the sim."""

from aic_render.viewer import LiveViewer
from kengoro_description import load_description


def test_without_a_display_the_viewer_says_why_and_takes_no_snapshot(monkeypatch):
    monkeypatch.delenv('DISPLAY', raising=False)
    monkeypatch.delenv('WAYLAND_DISPLAY', raising=False)
    infos, warnings, snapshots = [], [], []

    def snapshot():
        snapshots.append(1)
        raise AssertionError('no snapshot without a window')

    viewer = LiveViewer(load_description('elbow'), 1.0, snapshot, infos.append, warnings.append)
    viewer.start()
    viewer.stop()
    assert warnings == ["viewer not opened: no display (DISPLAY='')"]
    assert infos == [] and snapshots == [] and not viewer.opened.is_set()
