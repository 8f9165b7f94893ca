"""A one-line progress bar for long work on a terminal."""

from __future__ import annotations

import sys
import time
from typing import TextIO


class ProgressBar:
    """A one-line progress bar on ``stream``, shown only on a terminal and after ``delay`` s.

    Parameters
    ----------
    label : str
        What is being done, at the start of the line.
    unit : str
        What is counted (``"points"``).
    delay : float
        Seconds before the bar first shows: short work draws nothing.
    stream : text stream, optional
        Where to draw (default ``sys.stderr``); nothing is drawn unless it
        is a terminal, so logs and pipes stay clean.
    clock : callable, optional
        Seconds from a fixed point (default ``time.monotonic``).
    """

    def __init__(
        self,
        label: str,
        unit: str,
        delay: float = 1.0,
        stream: TextIO | None = None,
        clock=time.monotonic,
    ) -> None:
        self.label, self.unit, self.delay = label, unit, delay
        self.stream = stream or sys.stderr
        self.clock = clock
        self.start = clock()
        self.shown = False

    def __call__(self, done: int, total: int) -> None:
        """Show that ``done`` of ``total`` units are finished."""
        elapsed = self.clock() - self.start
        if not self.stream.isatty() or (not self.shown and elapsed < self.delay):
            return
        width = 30
        filled = round(width * done / total) if total else width
        bar = "#" * filled + "-" * (width - filled)
        self.stream.write(f"\r{self.label} [{bar}] {done}/{total} {self.unit}, {elapsed:.0f} s")
        self.stream.flush()
        self.shown = True

    def close(self) -> None:
        """End the bar's line, if one was drawn."""
        if self.shown:
            self.stream.write("\n")
            self.stream.flush()
