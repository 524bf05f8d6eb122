"""The video file: H.264 in MP4 through PyAV (imported when a writer opens)."""

import os
from pathlib import Path

import numpy as np


class VideoWriter:
    """H.264 in MP4 (yuv420p, what browsers and players take) through PyAV, written to a temporary file and
    moved into place when complete."""

    CRF = '20'
    """x264's constant quality: 20 keeps the thin wires' colours without visible blocks."""

    def __init__(self, path: Path, width: int, height: int, fps: float):
        from fractions import Fraction

        import av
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
