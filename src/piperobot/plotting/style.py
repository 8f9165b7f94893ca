"""The look every figure shares: one style, one palette, fixed layouts, reproducible files.

Margins are in inches (:func:`panels`), so the text around the panels keeps
its room at any height; :func:`finish` sets the ticks of every axis once
the data are drawn; :func:`save_figure` writes PDF and PNG with no date or
version that would change from run to run.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import matplotlib as mpl
import numpy as np
from matplotlib.artist import Artist
from matplotlib.axes import Axes
from matplotlib.axis import Axis
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.backends.backend_pdf import FigureCanvasPdf
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

#: Shared look: serif text at the size of a journal's captions, thin lines,
#: inward ticks on all sides, no chart junk.
STYLE: dict[Any, Any] = {
    "font.family": "serif",
    "font.serif": ["STIXGeneral", "DejaVu Serif"],
    "mathtext.fontset": "stix",
    "font.size": 8.0,
    "axes.labelsize": 8.0,
    "axes.titlesize": 8.0,
    "xtick.labelsize": 7.0,
    "ytick.labelsize": 7.0,
    "legend.fontsize": 7.0,
    "figure.titlesize": 8.0,
    "axes.linewidth": 0.6,
    "lines.linewidth": 0.8,
    "lines.markersize": 2.0,
    "xtick.direction": "in",
    "ytick.direction": "in",
    "xtick.top": True,
    "ytick.right": True,
    "xtick.major.width": 0.6,
    "ytick.major.width": 0.6,
    # no minor ticks on linear axes (they would double the drawing time); log axes get
    # theirs from finish(), where they help to read values off
    "xtick.minor.visible": False,
    "ytick.minor.visible": False,
    "axes.grid": False,
    "axes.formatter.use_mathtext": False,  # plain tick labels: a third faster to draw
    "axes.formatter.limits": (-3, 4),
    "axes.formatter.useoffset": False,
    # a legend inside a panel hides what lies under it; those above the panels have no frame
    "legend.frameon": True,
    "legend.framealpha": 1.0,
    "legend.facecolor": "white",
    "legend.edgecolor": "0.6",
    "legend.fancybox": False,
    "patch.linewidth": 0.5,
    "savefig.dpi": 200,  # the PNGs are for screens (the HTML report); the PDFs are vector
    "pdf.fonttype": 42,
    # the PDF writer sizes its font subsets by ps.fonttype: at Type 3's 256, a
    # minus sign or a Greek letter puts a second copy of the face in the file
    "ps.fonttype": 42,
    "svg.hashsalt": "piperobot",
}
#: Full text width of a journal page, in inches.
TEXT_WIDTH = 6.3
#: Height of a legend above the panels: its padding, and each row of entries (inches).
LEGEND_PAD = 0.1
LEGEND_ROW = 0.17
#: Room above a panel for a title (:func:`title_above`), in inches.
TITLE_ROOM = 0.2
#: Room below a panel for its tick labels and axis label, in inches.
XLABEL_ROOM = 0.4
#: Least distance of a major tick from an axis end it is not on, in points.
CORNER_ROOM = 4.0
#: The palette; each colour is written here once.
BLUE = "#1f3b73"
ORANGE = "#d95f02"
GREEN = "#1b9e77"
OCHRE = "#a6761d"
PURPLE = "#7570b3"
PINK = "#e7298a"
GREY = "#666666"
EXACT_COLOR = "#b9b9b9"
LAW_COLOR = "#e8a0a0"
OFF_LAW_COLOR = "#a50f15"
#: One colour and one marker per friction method, in every figure.
METHOD_COLORS = {"conventional": ORANGE, "improved": BLUE}
METHOD_MARKERS = {"conventional": "s", "improved": "o"}
#: Colours of series that are not methods (friction ratios): none of the methods' colours.
SERIES_COLORS = [GREEN, PURPLE, OCHRE, PINK, GREY]
#: One colour per solver of scipy's solve_ivp and of CVODE in the work-precision figures.
#: (Radau in grey: ochre, a friction ratio's colour elsewhere, reads as the
#: conventional method's orange in print.)
SOLVER_COLORS = {
    "RK45": GREEN,
    "DOP853": PURPLE,
    "LSODA": PINK,
    "Radau": GREY,
    "RK23": OCHRE,
    "BDF": OFF_LAW_COLOR,
    # SUNDIALS CVODE's two methods (diamonds, with a root function on v)
    "CVODE Adams": "#000000",
    "CVODE BDF": "#e6ab02",
}
#: The zero-velocity points of a case: black, no method's colour.
CROSSING_COLOR = "k"


def margins(
    width: float,
    height: float,
    rows: int,
    cols: int,
    *,
    left: float,
    right: float,
    bottom: float,
    top: float,
    wspace: float = 0.0,
    hspace: float = 0.0,
) -> dict[str, float]:
    """Gridspec fractions for margins and gaps given in inches.

    Parameters
    ----------
    width, height : float
        The figure's size, in inches.
    rows, cols : int
        The grid of panels.
    left, right, bottom, top : float
        Distance of the panels from each edge of the figure, in inches.
    wspace, hspace : float
        Gap between neighbouring panels, in inches.

    Returns
    -------
    dict of str to float
        ``left``, ``right``, ``bottom``, ``top``, ``wspace`` and ``hspace`` as
        :class:`matplotlib.gridspec.GridSpec` takes them.
    """
    panel_width = (width - left - right - (cols - 1) * wspace) / cols
    panel_height = (height - bottom - top - (rows - 1) * hspace) / rows
    return dict(
        left=left / width,
        right=1.0 - right / width,
        bottom=bottom / height,
        top=1.0 - top / height,
        wspace=wspace / panel_width,
        hspace=hspace / panel_height,
    )


def panels(
    width: float,
    panel_height: float,
    rows: int,
    cols: int,
    share: bool = False,
    **inches: float,
) -> tuple[Figure, list[Axes]]:
    """Make a figure with a fixed grid of axes, its margins and gaps in inches.

    The figure is as tall as its panels, gaps and margins, so that the text
    around the panels keeps its room however many rows there are. The
    layout is fixed here once: drawing does not lay out again.

    Parameters
    ----------
    width : float
        The figure's width, in inches.
    panel_height : float
        The height of each panel, in inches.
    rows, cols : int
        The grid of panels.
    share : bool
        Whether the panels share both axes (tick labels only at the outer ones).
    **inches : float
        ``left``, ``right``, ``bottom``, ``top``, ``wspace`` and ``hspace`` of
        :func:`margins`.

    Returns
    -------
    (Figure, list of Axes)
        The figure and its axes, row by row.
    """
    height = (
        inches["bottom"]
        + inches["top"]
        + rows * panel_height
        + (rows - 1) * inches.get("hspace", 0)
    )
    fig = Figure(figsize=(width, height))
    axes = fig.subplots(
        rows,
        cols,
        squeeze=False,
        sharex=share,
        sharey=share,
        gridspec_kw=margins(width, height, rows, cols, **inches),
    )
    return fig, list(axes.flat)


def legend_height(entries: int, ncols: int) -> float:
    """Height in inches that a legend above the panels (:func:`legend_above`) takes."""
    return LEGEND_PAD + LEGEND_ROW * math.ceil(entries / ncols)


def legend_above(fig: Figure, handles: list, labels: list[str], ncols: int, **kwargs) -> None:
    """Write a legend without a frame across the top of the figure, above every panel."""
    fig.legend(
        handles,
        labels,
        loc="upper center",
        bbox_to_anchor=(0.5, 1.0),
        ncols=ncols,
        frameon=False,
        borderaxespad=0.3,
        **kwargs,
    )


def caption_below(ax, caption: str, offset: float = -24) -> None:
    """Write a panel caption under the axis labels, as the paper does."""
    ax.annotate(
        caption,
        xy=(0.5, 0.0),
        xycoords="axes fraction",
        xytext=(0, offset),
        textcoords="offset points",
        ha="center",
        va="top",
    )


def title_above(ax, text: str, size: float | None = None) -> None:
    """Write a title above an axis (cheaper to draw than ``set_title``, which lays out ticks)."""
    ax.annotate(
        text,
        xy=(0.5, 1.0),
        xycoords="axes fraction",
        xytext=(0, 3),
        textcoords="offset points",
        ha="center",
        va="bottom",
        fontsize=size,
    )


def log_axes(ax: Axes, x: bool = True, y: bool = True) -> None:
    """Log scales; :func:`finish` chooses their ticks once the data are drawn."""
    if x:
        ax.set_xscale("log")
    if y:
        ax.set_yscale("log")


class _Scaled(mpl.ticker.ScalarFormatter):
    """Tick labels in units of a fixed power of ten, which the axis label states."""

    def __init__(self, exponent: int) -> None:
        super().__init__(useOffset=False)
        self.set_powerlimits((exponent, exponent))

    def get_offset(self) -> str:
        """Return nothing: the power of ten is in the axis label, not in an offset text."""
        return ""


def _linear_ticks(axis: Axis, exponent: int | None = None) -> int:
    """Plain tick labels, or labels in units of 10^n stated in the axis label.

    Where the largest value on a labelled axis is below 10^-2 or from 10^4
    up, its ticks are written in units of 10^n (n = the largest value's
    order of magnitude) and the label ends in "(x10^n)"; an unlabelled
    axis takes the ``exponent`` of the axis it zooms into (an inset's);
    every other axis is labelled in plain numbers. No axis gets an offset
    text. Returns the n used (0 for plain numbers).
    """
    label = axis.get_label_text()
    if exponent is None:
        size = float(np.max(np.abs(axis.get_view_interval())))
        exponent = math.floor(math.log10(size)) if size > 0 else 0
        exponent = exponent if label and not -3 < exponent < 4 else 0
    if exponent:
        axis.set_major_formatter(_Scaled(exponent))
        if label:
            axis.set_label_text(rf"{label} ($\times 10^{{{exponent}}}$)")
    else:
        formatter = mpl.ticker.ScalarFormatter(useOffset=False)
        formatter.set_scientific(False)
        axis.set_major_formatter(formatter)
    return exponent


def _shown(subs: tuple[float, ...], lo: float, hi: float) -> int:
    """Count the values ``sub * 10^k`` (``sub`` in ``subs``) from ``lo`` to ``hi``."""
    decades = 10.0 ** np.arange(math.floor(math.log10(lo)), math.ceil(math.log10(hi)) + 1)
    values = np.outer(decades, subs).ravel()
    return int(np.count_nonzero((values >= lo * (1 - 1e-9)) & (values <= hi * (1 + 1e-9))))


def _log_ticks(axis: Axis, length: float, room: float) -> None:
    """Ticks of a log axis that a reader can read values off.

    Labels at 1, 2 and 5 of each decade and minor ticks between them, where
    the axis has ``room`` inches for each of those labels; labels at every
    integer of the decade where it spans too little for three of them (at
    round numbers where it spans less than from one integer to the next);
    otherwise labels at the decades, with minor ticks up to four decades.
    """
    lo, hi = sorted(axis.get_view_interval())
    ticker = mpl.ticker
    formatter: ticker.Formatter = (
        ticker.FuncFormatter(lambda v, _: f"{v:g}")
        if lo >= 1e-3 and hi <= 1e4
        else ticker.LogFormatterSciNotation(labelOnlyBase=False)
    )
    # numticks: every decade, however many (the default thins them out, and drops subs)
    major: ticker.Locator = ticker.LogLocator(subs=(1.0, 2.0, 5.0), numticks=999)
    minor: tuple[float, ...] = (3.0, 4.0, 6.0, 7.0, 8.0, 9.0)
    count = _shown((1.0, 2.0, 5.0), lo, hi)
    every = tuple(float(k) for k in range(1, 10))
    if count < 3:  # two labels of 1, 2 and 5 are too few to read a value off
        major, minor = ticker.LogLocator(subs=every, numticks=999), ()
        if _shown(every, lo, hi) < 2:
            major = ticker.MaxNLocator(nbins=3)
    elif length < room * count:
        major, formatter = ticker.LogLocator(), ticker.LogFormatterSciNotation()
        minor = tuple(range(2, 10)) if math.log10(hi / lo) <= 4.0 else ()
    axis.set_major_locator(major)
    axis.set_major_formatter(formatter)
    axis.set_minor_locator(
        ticker.LogLocator(subs=minor, numticks=999) if minor else ticker.NullLocator()
    )
    axis.set_minor_formatter(ticker.NullFormatter())


def _clear_corners(ax: Axes, axis: Axis, length: float) -> None:
    """Widen the limits of ``axis`` so that no major tick falls just inside one of its ends.

    A tick a hair inside an end reads as a stray mark at the corner of the
    frame; one on the end merges with the frame and is left there.
    """
    scale = axis.get_transform()
    get, put = (ax.get_xlim, ax.set_xlim) if axis is ax.xaxis else (ax.get_ylim, ax.set_ylim)
    lo, hi = scale.transform(np.array(get(), dtype=float))
    if hi < lo:
        return
    room = (hi - lo) * CORNER_ROOM / (72.0 * length)
    ticks = scale.transform(np.asarray(axis.get_majorticklocs(), dtype=float))
    tiny = 1e-9 * (hi - lo)
    near_lo = ticks[(ticks > lo + tiny) & (ticks < lo + room)]
    near_hi = ticks[(ticks < hi - tiny) & (ticks > hi - room)]
    if near_lo.size or near_hi.size:
        new_lo = near_lo.min() - 1.2 * room if near_lo.size else lo
        new_hi = near_hi.max() + 1.2 * room if near_hi.size else hi
        put(*scale.inverted().transform(np.array([new_lo, new_hi])))


def finish(fig: Figure) -> None:
    """Set the ticks of every axis of ``fig`` once its data are drawn.

    Log axes get readable labels and minor ticks (:func:`_log_ticks`), linear
    ones plain labels without an offset text (:func:`_linear_ticks`; an
    inset in the units of its parent axes), and no major tick stays a hair
    inside an axis end (:func:`_clear_corners`). Then the ticks are fixed
    (:func:`_freeze_ticks`), once every limit is final (shared axes widen together).
    """
    todo: list[tuple[Any, list[int | None]]] = [(ax, [None, None]) for ax in fig.axes]
    finished: list[Axis] = []
    while todo:
        ax, inherited = todo.pop(0)
        if not (ax.get_visible() and ax.axison):
            continue
        width, height = ax.get_position().size * fig.get_size_inches()
        exponents: list[int | None] = []
        # room each tick label of a log axis needs: a number's width, a line's height
        for axis, length, room, exponent in (
            (ax.xaxis, width, 0.4, inherited[0]),
            (ax.yaxis, height, 0.18, inherited[1]),
        ):
            if axis.get_scale() == "log":
                _log_ticks(axis, length, room)
                exponents.append(None)
            else:
                exponents.append(_linear_ticks(axis, exponent))
            _clear_corners(ax, axis, length)
            finished.append(axis)
        todo.extend((child, exponents) for child in ax.child_axes)
    # shared axes share their locators: read every axis's minor ticks before any is fixed
    minor = [axis.get_minorticklocs() for axis in finished]
    for axis, locs in zip(finished, minor, strict=True):
        _freeze_ticks(axis, locs)


def tick_ends(axis: Axis, ends: tuple[float, float], room: float = 0.1) -> None:
    """Label both ends of a range on an axis that :func:`finish` has fixed.

    Major ticks closer to an end than ``room`` of the axis's length (in its
    scale) give way to the end's, labelled ``%g``.
    """
    scale = axis.get_transform()
    lo, hi = scale.transform(np.array(axis.get_view_interval(), dtype=float))
    marks = scale.transform(np.array(ends, dtype=float))
    locs = [float(loc) for loc in axis.get_majorticklocs()]
    kept = [
        (loc, label)
        for loc, label in zip(locs, axis.get_major_formatter().format_ticks(locs), strict=True)
        if np.min(np.abs(scale.transform(np.array([loc]))[0] - marks)) > room * (hi - lo)
    ]
    kept += [(end, f"{end:g}") for end in ends]
    kept.sort()
    axis.set_major_locator(mpl.ticker.FixedLocator([loc for loc, _ in kept]))
    axis.set_major_formatter(mpl.ticker.FixedFormatter([label for _, label in kept]))


def _freeze_ticks(axis: Axis, minor: np.ndarray) -> None:
    """Fix the ticks and labels the locators and formatters chose for the final limits.

    The layout is fixed, so each of the two formats would otherwise ask the
    locators and formatters again for the same answer. ``minor`` are the
    minor ticks chosen, drawn by :func:`_minor_marks`.
    """
    ticker = mpl.ticker
    major = axis.get_majorticklocs().tolist()
    labels = axis.get_major_formatter().format_ticks(major)
    axis.set_major_locator(ticker.FixedLocator(major))
    axis.set_major_formatter(ticker.FixedFormatter(labels))
    axis.set_minor_locator(ticker.NullLocator())
    _minor_marks(axis, minor)


class _MinorTicks(Artist):
    """The minor tick marks of one axis: a line of marks per side, drawn where the axis draws.

    Not a Line2D of the axes, so that ``ax.lines`` keeps only the data.
    """

    def __init__(self, lines: list[Line2D], zorder: float, gid: str) -> None:
        super().__init__()
        self.lines = lines
        self.set(zorder=zorder, gid=gid)

    def draw(self, renderer: Any) -> None:
        """Draw the marks of every side."""
        if self.get_visible():
            for line in self.lines:
                line.draw(renderer)


def _minor_marks(axis: Axis, locs: np.ndarray) -> None:
    """Draw the minor ticks of ``axis`` at ``locs`` as one line of tick marks per side.

    A minor tick has no label, yet matplotlib builds a Tick for each (two
    lines, two texts) and draws its mark on its own; a log axis has dozens.
    The marks are copied from a Tick that matplotlib styles itself, so they
    look the same, and only those inside the view are drawn, as the axis
    would.
    """
    ax = axis.axes
    scale = axis.get_transform()
    lo, hi = sorted(scale.transform(np.array(axis.get_view_interval(), dtype=float)))
    at = scale.transform(np.asarray(locs, dtype=float))
    slack = 1e-10 * (hi - lo)
    locs = np.asarray(locs, dtype=float)[(at >= lo - slack) & (at <= hi + slack)]
    if not locs.size:
        return
    tick = axis.get_minor_ticks(1)[0]
    lines = []
    for line in (tick.tick1line, tick.tick2line):
        if not line.get_visible():
            continue
        # the side, in axes units: ([0], [0]) at one end, 1 in place of a 0 at the other
        x, y = (float(np.asarray(values)[0]) for values in line.get_data())
        if axis is ax.xaxis:
            marks = Line2D(locs, np.full(locs.size, y))
        else:
            marks = Line2D(np.full(locs.size, x), locs)
        marks.update_from(line)
        marks.set(transform=line.get_transform(), clip_on=False)
        lines.append(marks)
    letter = "x" if axis is ax.xaxis else "y"
    ax.add_artist(_MinorTicks(lines, axis.get_zorder(), f"minor {letter} ticks"))


def exact_under(ax, x: np.ndarray, y: np.ndarray) -> None:
    """Draw the exact curve, wide and light, under the computed one."""
    ax.plot(x, y, color=EXACT_COLOR, linewidth=2.2, solid_capstyle="round", zorder=1)


def save_figure(fig: Figure, pdf_path: str | Path, png_path: str | Path) -> None:
    """Write ``fig`` as PDF and PNG with fixed metadata (byte-reproducible)."""
    with mpl.rc_context(STYLE):
        FigureCanvasPdf(fig).print_figure(
            pdf_path, metadata={"CreationDate": None, "Creator": "piperobot", "Producer": None}
        )
        FigureCanvasAgg(fig).print_figure(png_path, metadata={"Software": None})
