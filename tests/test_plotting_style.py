"""The look every figure shares (plotting.style): what the files hold."""

import io
import re

import matplotlib as mpl
import numpy as np
import pytest
from matplotlib.backends.backend_agg import FigureCanvasAgg

from piperobot.plotting.style import STYLE, finish, panels, save_figure


def test_a_face_is_embedded_once_with_minus_signs_and_greek_letters(tmp_path):
    # characters past the first 256 (the minus sign, omega) once went into a
    # second subset of the same face, embedded beside the first
    with mpl.rc_context(STYLE):
        fig, (ax,) = panels(3.0, 1.5, 1, 1, left=0.5, right=0.1, bottom=0.4, top=0.1)
        ax.plot([-2.0, 1.0], [-1.0, 3.0])
        ax.set_xlabel("\u03c9 \u00d7 \u03c0 \u2212 1")
    save_figure(fig, tmp_path / "f.pdf", tmp_path / "f.png")
    faces = re.findall(rb"/FontName /[A-Z]{6}\+(\S+)", (tmp_path / "f.pdf").read_bytes())
    assert faces == [b"STIXGeneral-Regular"]


def _log_panels(share):
    with mpl.rc_context(STYLE):
        fig, axes = panels(4.0, 1.2, 2, 2, share=share, left=0.6, right=0.1, bottom=0.4, top=0.1)
        for k, ax in enumerate(axes):
            ax.loglog([0.02, 30.0], [1e-3 * (k + 1), 0.5])
        finish(fig)
    return fig


def _pixels(fig):
    buffer = io.BytesIO()
    with mpl.rc_context(STYLE):
        FigureCanvasAgg(fig).print_figure(buffer, format="png")
    return np.asarray(mpl.image.imread(io.BytesIO(buffer.getvalue()), format="png"))


def minor_ticks(ax, letter):
    return [a for a in ax.get_children() if a.get_gid() == f"minor {letter} ticks"]


@pytest.mark.parametrize("share", [False, True])
def test_minor_ticks_are_drawn_as_matplotlib_draws_them(share):
    # finish() draws the minor ticks of a log axis as one line of marks per
    # side instead of a Tick each; put matplotlib's own ticks back in their
    # place and the pixels must not change (shared axes share their locators)
    fig = _log_panels(share)
    drawn = _pixels(fig)
    for ax in fig.axes:
        assert all(line.get_gid() is None for line in ax.lines)  # ax.lines: the data alone
        for letter, axis in (("x", ax.xaxis), ("y", ax.yaxis)):
            (marks,) = minor_ticks(ax, letter)
            assert len(marks.lines) == 2  # inward ticks on both sides, as STYLE asks
            line = marks.lines[0]
            locs = line.get_xdata() if letter == "x" else line.get_ydata()
            assert len(locs) > 5
            axis.set_minor_locator(mpl.ticker.FixedLocator(locs))
            marks.remove()
    assert np.array_equal(_pixels(fig), drawn)
