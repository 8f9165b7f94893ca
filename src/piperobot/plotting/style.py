"""The look every figure shares: one style, one palette, fixed layouts, reproducible files.

:func:`save_figure` writes PDF and PNG with no date or version that would
change from run to run.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import matplotlib as mpl
import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.backends.backend_pdf import FigureCanvasPdf
from matplotlib.figure import Figure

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
    "xtick.minor.visible": False,  # minor ticks would double the drawing time
    "ytick.minor.visible": False,
    "axes.grid": False,
    "axes.formatter.use_mathtext": False,  # plain tick labels: a third faster to draw
    "axes.formatter.limits": (-3, 4),
    "legend.frameon": False,
    "savefig.dpi": 200,  # the PNGs are for screens (the HTML report); the PDFs are vector
    "pdf.fonttype": 42,
    "svg.hashsalt": "piperobot",
}
#: Full text width of a journal page, in inches.
TEXT_WIDTH = 6.3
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
#: One colour per friction method, in every figure.
METHOD_COLORS = {"conventional": ORANGE, "improved": BLUE}
#: One colour per solver of scipy's solve_ivp in the work-precision figures.
SOLVER_COLORS = {
    "RK45": GREEN,
    "DOP853": PURPLE,
    "LSODA": PINK,
    "Radau": OCHRE,
    "RK23": GREY,
    "BDF": OFF_LAW_COLOR,
}
LINE_COLOR = METHOD_COLORS["improved"]
CROSSING_COLOR = METHOD_COLORS["conventional"]


def panels(width: float, height: float, rows: int, cols: int, margins: dict):
    """Make a figure with a fixed grid of axes (fixed margins draw fast)."""
    fig = Figure(figsize=(width, height))
    axes = fig.subplots(rows, cols, squeeze=False, gridspec_kw=margins)
    return fig, list(axes.flat)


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


def log_axes(ax, x: bool = True, y: bool = True) -> None:
    """Log scales without minor ticks (they would take most of the drawing time)."""
    if x:
        ax.set_xscale("log")
    if y:
        ax.set_yscale("log")
    ax.minorticks_off()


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
