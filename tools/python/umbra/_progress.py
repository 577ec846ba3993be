"""The progress bar `Scenario.run(progress=True)` draws on stderr."""

from __future__ import annotations

import sys
import time
from typing import Optional, TextIO


class ProgressBar:
    """A one-line text bar, redrawn in place at most ten times a second.

    Called with the fraction of the run done, in [0, 1]; `close()` ends the line.
    """

    def __init__(self, label: str, stream: Optional[TextIO] = None, width: int = 30) -> None:
        self._label = label
        self._stream = stream if stream is not None else sys.stderr
        self._width = width
        self._start = time.monotonic()
        self._last_draw = 0.0
        self._drawn = False

    def __call__(self, fraction: float) -> None:
        now = time.monotonic()
        if fraction < 1.0 and now - self._last_draw < 0.1:
            return
        self._last_draw = now
        fraction = min(max(fraction, 0.0), 1.0)
        filled = int(round(fraction * self._width))
        bar = "#" * filled + "." * (self._width - filled)
        self._stream.write(f"\r{self._label} [{bar}] {100.0 * fraction:5.1f}%  {now - self._start:6.1f} s")
        self._stream.flush()
        self._drawn = True

    def close(self) -> None:
        if self._drawn:
            self._stream.write("\n")
            self._stream.flush()
            self._drawn = False
