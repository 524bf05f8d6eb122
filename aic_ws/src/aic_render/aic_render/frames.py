"""A video frame composed around the panels MuJoCo drew (PIL): above each column the caption (the
controller, the sim time, the peak tension of that moment and its muscle), below the panels the legend of
the tension scale and the step the experiment is in."""

import numpy as np
from PIL import Image, ImageDraw, ImageFont

from aic_common.constants import KGF

CAPTION_HEIGHT = 44
LEGEND_HEIGHT = 56
"""px: the caption strip above the panels (two lines per controller) and the legend strip below them."""


_TEXT = (235, 235, 235)
_DIM = (150, 150, 150)
_STRIP = (24, 24, 28)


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
