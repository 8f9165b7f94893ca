"""Figures of one case: dynamics, phase trajectories and force-velocity.

Each function turns samples into a :class:`matplotlib.figure.Figure` in the
one shared style :data:`STYLE`; :func:`save_figure` writes it as PDF and PNG
with no date or version that would change from run to run. Panel captions
sit under the panels and follow the paper's wording.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib as mpl
import numpy as np
import pandas as pd
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.backends.backend_pdf import FigureCanvasPdf
from matplotlib.figure import Figure

from piperobot.config import ModelParams

#: Shared look: serif text at the size of a journal's captions, thin lines,
#: inward ticks on all sides, no chart junk.
STYLE = {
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
    "savefig.dpi": 300,
    "pdf.fonttype": 42,
    "svg.hashsalt": "piperobot",
}
#: Full text width of a journal page, in inches.
TEXT_WIDTH = 6.3
LINE_COLOR = "#1f3b73"
LAW_COLOR = "#b22222"
CROSSING_COLOR = "#d95f02"


def _panels(width: float, height: float, rows: int, cols: int, margins: dict):
    """Make a figure with a fixed grid of axes (fixed margins draw fast)."""
    fig = Figure(figsize=(width, height))
    axes = fig.subplots(rows, cols, squeeze=False, gridspec_kw=margins)
    return fig, axes.flat


def _caption(ax, caption: str) -> None:
    """Write a panel caption under the axis labels, as the paper does."""
    ax.annotate(
        caption,
        xy=(0.5, 0.0),
        xycoords="axes fraction",
        xytext=(0, -24),
        textcoords="offset points",
        ha="center",
        va="top",
    )


def dynamics_figure(samples: pd.DataFrame) -> Figure:
    """Four panels against time: a) x, b) v, c) a, d) v*a."""
    panels = [
        ("x", "a) Displacement as function of time", "$x$"),
        ("v", "b) Velocity as function of time", r"$\dot{x}$"),
        ("a", "c) Acceleration as function of time", r"$\ddot{x}$"),
        (
            "va",
            "d) Velocity multiplied by acceleration as function of time",
            r"$\dot{x}\,\ddot{x}$",
        ),
    ]
    t = samples["t"].to_numpy()
    with mpl.rc_context(STYLE):
        fig, axes = _panels(
            TEXT_WIDTH,
            0.62 * TEXT_WIDTH,
            2,
            2,
            dict(left=0.075, right=0.985, bottom=0.125, top=0.985, wspace=0.2, hspace=0.62),
        )
        for ax, (column, caption, ylabel) in zip(axes, panels, strict=True):
            ax.plot(t, samples[column].to_numpy(), color=LINE_COLOR)
            ax.set_xlim(t[0], t[-1])
            ax.set_xlabel("$t$", labelpad=1)
            ax.set_ylabel(ylabel, labelpad=2)
            _caption(ax, caption)
    return fig


def phase_figure(samples: pd.DataFrame) -> Figure:
    """Three phase trajectories: a) v(x), b) a(v), c) v*a(x)."""
    panels = [
        ("x", "v", "a) Velocity as function of displacement", "$x$", r"$\dot{x}$"),
        ("v", "a", "b) Acceleration as function of velocity", r"$\dot{x}$", r"$\ddot{x}$"),
        (
            "x",
            "va",
            "c) Velocity multiplied by acceleration\nas function of displacement",
            "$x$",
            r"$\dot{x}\,\ddot{x}$",
        ),
    ]
    with mpl.rc_context(STYLE):
        fig, axes = _panels(
            TEXT_WIDTH,
            0.36 * TEXT_WIDTH,
            1,
            3,
            dict(left=0.07, right=0.99, bottom=0.29, top=0.975, wspace=0.32),
        )
        for ax, (xcol, ycol, caption, xlabel, ylabel) in zip(axes, panels, strict=True):
            ax.plot(samples[xcol].to_numpy(), samples[ycol].to_numpy(), color=LINE_COLOR)
            ax.set_xlabel(xlabel, labelpad=1)
            ax.set_ylabel(ylabel, labelpad=2)
            _caption(ax, caption)
    return fig


def force_figure(samples: pd.DataFrame, model: ModelParams) -> Figure:
    """Friction force P against velocity, with the law (2) and a zoom on the origin.

    The samples are drawn as points joined in time order; the two branches
    P = 2 h2 v (v > 0) and P = 2 h1 v (v < 0) are drawn as dashed lines, so
    that points off the law stand out. The inset magnifies the origin, where
    the two methods differ.
    """
    v = samples["v"].to_numpy()
    force = samples["P"].to_numpy()
    crossing = samples["crossing"].to_numpy()
    with mpl.rc_context(STYLE):
        fig, (ax,) = _panels(
            0.55 * TEXT_WIDTH,
            0.45 * TEXT_WIDTH,
            1,
            1,
            dict(left=0.14, right=0.975, bottom=0.13, top=0.975),
        )
        ax.set_xlabel(r"$\dot{x}$")
        ax.set_ylabel("$P$")
        _draw_force(ax, v, force, crossing, model, v.min(), v.max())
        ax.axhline(0.0, color="0.6", linewidth=0.4, zorder=0)
        ax.axvline(0.0, color="0.6", linewidth=0.4, zorder=0)
        ax.legend(loc="upper left")
        # the inset spans 6 % of the velocity range on each side of zero
        zoom = 0.06 * np.max(np.abs(v))
        near = np.abs(v) <= zoom
        law = np.array([-2 * model.h1 * zoom, 2 * model.h2 * zoom])
        low, high = min(law.min(), force[near].min()), max(law.max(), force[near].max())
        pad = 0.1 * (high - low)
        inset = ax.inset_axes((0.62, 0.08, 0.35, 0.35))
        _draw_force(inset, v, force, crossing, model, -zoom, zoom)
        inset.set_xlim(-zoom, zoom)
        inset.set_ylim(low - pad, high + pad)
        inset.tick_params(labelsize=5.5)
        inset.set_title("near the origin", fontsize=6.0, pad=2)
        ax.indicate_inset_zoom(inset, edgecolor="0.4", linewidth=0.5)
    return fig


def _draw_force(ax, v, force, crossing, model: ModelParams, v_min: float, v_max: float) -> None:
    ax.plot(
        v, force, color=LINE_COLOR, marker="o", markersize=1.6, linewidth=0.5, label="computed"
    )
    if crossing.any():
        ax.plot(
            v[crossing],
            force[crossing],
            linestyle="none",
            marker="o",
            markersize=2.8,
            markerfacecolor="none",
            markeredgecolor=CROSSING_COLOR,
            markeredgewidth=0.6,
            label="zero-velocity points",
        )
    backward, forward = np.array([min(v_min, 0.0), 0.0]), np.array([0.0, max(v_max, 0.0)])
    law = {"color": LAW_COLOR, "linestyle": "--", "linewidth": 0.6}
    ax.plot(forward, 2 * model.h2 * forward, label="law (2)", **law)
    ax.plot(backward, 2 * model.h1 * backward, **law)


def save_figure(fig: Figure, pdf_path: str | Path, png_path: str | Path) -> None:
    """Write ``fig`` as PDF and PNG with fixed metadata (byte-reproducible)."""
    with mpl.rc_context(STYLE):
        FigureCanvasPdf(fig).print_figure(
            pdf_path, metadata={"CreationDate": None, "Creator": "piperobot", "Producer": None}
        )
        FigureCanvasAgg(fig).print_figure(png_path, metadata={"Software": None})
