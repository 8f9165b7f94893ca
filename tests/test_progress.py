"""The progress bar of long commands (progress)."""

import io

from piperobot.progress import ProgressBar


class Terminal(io.StringIO):
    def isatty(self):
        return True


class Clock:
    def __init__(self):
        self.now = 0.0

    def __call__(self):
        return self.now


def test_the_bar_waits_for_its_delay_then_draws_one_line_it_ends():
    stream, clock = Terminal(), Clock()
    bar = ProgressBar("design", "points", delay=1.0, stream=stream, clock=clock)
    bar(10, 100)
    assert stream.getvalue() == ""  # short work draws nothing
    clock.now = 2.0
    bar(50, 100)
    clock.now = 3.0
    bar(100, 100)
    bar.close()
    text = stream.getvalue()
    assert text.count("\r") == 2 and text.endswith("\n") and text.count("\n") == 1
    assert "design [###############---------------] 50/100 points, 2 s" in text
    assert "100/100 points, 3 s" in text


def test_nothing_is_drawn_on_a_pipe_or_in_a_log():
    stream, clock = io.StringIO(), Clock()
    bar = ProgressBar("design", "points", delay=0.0, stream=stream, clock=clock)
    clock.now = 5.0
    bar(1, 2)
    bar.close()
    assert stream.getvalue() == ""
