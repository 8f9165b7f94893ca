"""The three figures of a case, after the paper's panels: dynamics, phase trajectories, force.

Each function takes the data to draw and returns a :class:`matplotlib.figure.Figure`;
nothing is computed here but the layout.
"""

from __future__ import annotations

import matplotlib as mpl
import numpy as np
import pandas as pd
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from piperobot.casedata import CaseFigureData
from piperobot.config import Case, ModelParams
from piperobot.outputs import FIGURE_KINDS
from piperobot.plotting.style import (
    CROSSING_COLOR,
    EXACT_COLOR,
    LAW_COLOR,
    METHOD_COLORS,
    OFF_LAW_COLOR,
    STYLE,
    TEXT_WIDTH,
    caption_below,
    exact_under,
    finish,
    legend_above,
    legend_height,
    panels,
    title_above,
)


def dynamics_figure(
    samples: pd.DataFrame, exact: pd.DataFrame | None = None, method: str = "improved"
) -> Figure:
    """Four panels against time: a) x, b) v, c) a, d) v*a.

    Parameters
    ----------
    samples : pandas.DataFrame
        Computed samples (columns of spec section 4).
    exact : pandas.DataFrame, optional
        Exact samples on a fine grid, drawn wide and light underneath.
    method : str
        The friction method of the samples, which gives their colour.
    """
    color = METHOD_COLORS[method]
    contents = [
        ("x", "a) displacement", "$x$"),
        ("v", "b) velocity", r"$\dot{x}$"),
        ("a", "c) acceleration", r"$\ddot{x}$"),
        (
            "va",
            "d) velocity times acceleration",
            r"$\dot{x}\,\ddot{x}$",
        ),
    ]
    t = samples["t"].to_numpy()
    with mpl.rc_context(STYLE):
        fig, axes = panels(
            TEXT_WIDTH,
            1.25,
            2,
            2,
            left=0.5,
            right=0.1,
            bottom=0.52,
            top=legend_height(2, 2) if exact is not None else 0.1,
            wspace=0.5,
            hspace=0.78,
        )
        for ax, (column, caption, ylabel) in zip(axes, contents, strict=True):
            if exact is not None:
                exact_under(ax, exact["t"].to_numpy(), exact[column].to_numpy())
            ax.plot(t, samples[column].to_numpy(), color=color, zorder=2)
            ax.set_xlim(t[0], t[-1])
            ax.set_xlabel("$t$", labelpad=1)
            ax.set_ylabel(ylabel, labelpad=2)
            caption_below(ax, caption)
        if exact is not None:
            _exact_legend(fig, color)
        finish(fig)
    return fig


def _exact_legend(fig: Figure, color: str) -> None:
    handles = [
        mpl.lines.Line2D([], [], color=color, linewidth=0.8),
        mpl.lines.Line2D([], [], color=EXACT_COLOR, linewidth=2.2),
    ]
    legend_above(fig, handles, ["computed", "exact"], 2, handlelength=2.5)


def phase_figure(
    samples: pd.DataFrame, exact: pd.DataFrame | None = None, method: str = "improved"
) -> Figure:
    """Three phase trajectories: a) v(x), b) a(v), c) v*a(x); exact ones underneath.

    The arguments are those of :func:`dynamics_figure`.
    """
    color = METHOD_COLORS[method]
    contents = [
        ("x", "v", "a) velocity against displacement", "$x$", r"$\dot{x}$"),
        ("v", "a", "b) acceleration against velocity", r"$\dot{x}$", r"$\ddot{x}$"),
        (
            "x",
            "va",
            "c) velocity times acceleration\nagainst displacement",
            "$x$",
            r"$\dot{x}\,\ddot{x}$",
        ),
    ]
    with mpl.rc_context(STYLE):
        fig, axes = panels(
            TEXT_WIDTH,
            1.48,
            1,
            3,
            left=0.45,
            right=0.08,
            bottom=0.7,
            top=legend_height(2, 2) if exact is not None else 0.1,
            wspace=0.5,
        )
        for ax, (xcol, ycol, caption, xlabel, ylabel) in zip(axes, contents, strict=True):
            if exact is not None:
                exact_under(ax, exact[xcol].to_numpy(), exact[ycol].to_numpy())
            ax.plot(samples[xcol].to_numpy(), samples[ycol].to_numpy(), color=color, zorder=2)
            ax.set_xlabel(xlabel, labelpad=1)
            ax.set_ylabel(ylabel, labelpad=2)
            caption_below(ax, caption)
        if exact is not None:
            _exact_legend(fig, color)
        finish(fig)
    return fig


def force_figure(
    samples: pd.DataFrame, model: ModelParams, off: np.ndarray, method: str = "improved"
) -> Figure:
    """Friction force P against velocity, the law (2) underneath, an inset at the origin.

    Parameters
    ----------
    samples : pandas.DataFrame
        Computed samples.
    model : ModelParams
        The model, for the two branches of the law.
    off : ndarray of bool, shape (n,)
        The samples off the law (:func:`piperobot.metrics.off_law`).
    method : str
        The friction method of the samples, which gives their colour.

    Notes
    -----
    The samples are points joined in time order. The law P = 2 h2 v (v > 0),
    2 h1 v (v < 0) is drawn wide and light under them, so both stay visible;
    samples off the law are marked with crosses, the zero-velocity points of
    the improved method with wider circles around them. The inset spans
    every off-law sample; a frame on the main axes shows where it zooms in.
    """
    color = METHOD_COLORS[method]
    v = samples["v"].to_numpy()
    force = samples["P"].to_numpy()
    crossing = samples["crossing"].to_numpy()
    entries = 2 + int(crossing.any()) + int(off.any())
    with mpl.rc_context(STYLE):
        fig, (ax,) = panels(
            0.55 * TEXT_WIDTH,
            2.5,
            1,
            1,
            left=0.5,
            right=0.1,
            bottom=0.38,
            top=legend_height(entries, 2),
        )
        ax.set_xlabel(r"$\dot{x}$")
        ax.set_ylabel("$P$")
        _draw_force(ax, v, force, crossing, off, model, v.min(), v.max(), color)
        ax.axhline(0.0, color="0.6", linewidth=0.4, zorder=0)
        ax.axvline(0.0, color="0.6", linewidth=0.4, zorder=0)
        # above the panel: the zero lines cross every corner of it
        legend_above(fig, *ax.get_legend_handles_labels(), 2, handlelength=1.8)
        (v_lo, v_hi), (p_lo, p_hi) = _inset_limits(v, force, off, model, ax)
        inset = ax.inset_axes(_inset_place(ax))
        _draw_force(inset, v, force, crossing, off, model, v_lo, v_hi, color)
        inset.axhline(0.0, color="0.6", linewidth=0.4, zorder=0)
        inset.axvline(0.0, color="0.6", linewidth=0.4, zorder=0)
        inset.set_xlim(v_lo, v_hi)
        inset.set_ylim(p_lo, p_hi)
        inset.tick_params(labelsize=5.5)
        # few ticks: the inset is an inch wide, its labels may take five digits
        for axis in (inset.xaxis, inset.yaxis):
            axis.set_major_locator(mpl.ticker.MaxNLocator(nbins=3, steps=[1, 2, 3, 4, 5, 10]))
        title_above(inset, "near the origin", 6.0)
        # a frame without the connecting lines, which would cross the inset's title
        ax.indicate_inset(
            (v_lo, p_lo, v_hi - v_lo, p_hi - p_lo), edgecolor="0.4", linewidth=0.5, alpha=1.0
        )
        finish(fig)
    return fig


#: Sizes (width, height) the force figure's inset may take, largest first, and its
#: room for tick labels (left, below) and title (above), in fractions of the main axes.
INSET_SIZES = sorted(
    ((w, h) for w in (0.37, 0.3, 0.24, 0.2) for h in (0.37, 0.3, 0.24, 0.2)),
    key=lambda s: -s[0] * s[1],
)
INSET_LEFT = 0.09
INSET_BELOW = 0.065
INSET_TITLE = 0.065
#: Least distance of the inset and its labels from a line's centre (wide lines, markers).
INSET_CLEAR = 0.03


def _axes_points(ax: Axes) -> np.ndarray:
    """Every line of ``ax`` as points in axes fractions: its vertices and its segments' points."""
    parts = [np.empty((0, 2))]
    to_axes = ax.transAxes.inverted()
    for line in ax.lines:
        xy = to_axes.transform(line.get_transform().transform(line.get_xydata()))
        xy = xy[np.isfinite(xy).all(axis=1)]
        if len(xy) > 1:
            along = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(xy, axis=0).T))])
            at = np.arange(0.0, along[-1], 0.005)
            parts.append(
                np.column_stack([np.interp(at, along, xy[:, 0]), np.interp(at, along, xy[:, 1])])
            )
        parts.append(xy)
    return np.concatenate(parts)


def _inset_place(ax: Axes) -> tuple[float, float, float, float]:
    """Find a corner of ``ax`` where the inset, its tick labels and title cover no line.

    The inset's sizes are tried from the largest, each in the corners in
    turn (lower right, upper left, upper right, lower left). Returns (x, y,
    width, height) in axes fractions; where no corner is free, the place
    that covers the fewest points of the lines.
    """
    points = _axes_points(ax)
    best: tuple[int, tuple[float, float, float, float]] | None = None
    edge = 0.035  # clear of the main axes' inward ticks
    left, bottom = edge + INSET_LEFT, edge + INSET_BELOW
    for width, height in INSET_SIZES:
        right, top = 1.0 - edge - width, 1.0 - edge - INSET_TITLE - height
        for x, y in ((right, bottom), (left, top), (right, top), (left, bottom)):
            x0, y0 = x - INSET_LEFT - INSET_CLEAR, y - INSET_BELOW - INSET_CLEAR
            x1, y1 = x + width + INSET_CLEAR, y + height + INSET_TITLE + INSET_CLEAR
            inside = (points[:, 0] > x0) & (points[:, 0] < x1)
            covered = int(np.count_nonzero(inside & (points[:, 1] > y0) & (points[:, 1] < y1)))
            if not covered:
                return (x, y, width, height)
            if best is None or covered < best[0]:
                best = (covered, (x, y, width, height))
    assert best is not None
    return best[1]


def _inset_limits(v, force, off, model: ModelParams, main: Axes):
    """Velocity and force ranges that hold the origin and every off-law sample.

    They stay within those of the ``main`` axes: the inset zooms in, never out.
    """
    span = float(np.max(np.abs(v))) or 1.0
    v_off = v[off]
    v_lo, v_hi = min(0.0, *v_off) if v_off.size else 0.0, max(0.0, *v_off) if v_off.size else 0.0
    width = max(v_hi - v_lo, 0.04 * span)
    v_lo, v_hi = v_lo - 0.2 * width, v_hi + 0.2 * width
    near = (v >= v_lo) & (v <= v_hi)
    law = [2 * model.h1 * v_lo, 2 * model.h2 * v_hi, 0.0]
    p_lo = min(*law, *force[near]) if near.any() else min(law)
    p_hi = max(*law, *force[near]) if near.any() else max(law)
    pad = 0.1 * ((p_hi - p_lo) or 1.0)
    (x_lo, x_hi), (y_lo, y_hi) = main.get_xlim(), main.get_ylim()
    return (max(v_lo, x_lo), min(v_hi, x_hi)), (max(p_lo - pad, y_lo), min(p_hi + pad, y_hi))


def _draw_force(ax, v, force, crossing, off, model: ModelParams, v_min, v_max, color) -> None:
    backward, forward = np.array([min(v_min, 0.0), 0.0]), np.array([0.0, max(v_max, 0.0)])
    law = {"color": LAW_COLOR, "linewidth": 2.6, "solid_capstyle": "butt", "zorder": 1}
    ax.plot(forward, 2 * model.h2 * forward, label="law (2)", **law)
    ax.plot(backward, 2 * model.h1 * backward, **law)
    ax.plot(
        v,
        force,
        color=color,
        marker="o",
        markersize=1.5,
        linewidth=0.45,
        label="computed",
        zorder=2,
    )
    if crossing.any():
        ax.plot(
            v[crossing],
            force[crossing],
            linestyle="none",
            marker="o",
            markersize=5.0,  # wider than a cross, so that one at the same place stays seen
            markerfacecolor="none",
            markeredgecolor=CROSSING_COLOR,
            markeredgewidth=0.6,
            label="zero-velocity points",
            zorder=5,
        )
    if off.any():
        ax.plot(
            v[off],
            force[off],
            linestyle="none",
            marker="x",
            markersize=3.2,
            markeredgewidth=0.7,
            color=OFF_LAW_COLOR,
            label="off the law",
            zorder=4,
        )


def case_figures(data: CaseFigureData, case: Case) -> dict[str, Figure]:
    """Draw the three figures of a case, by kind (:data:`piperobot.outputs.FIGURE_KINDS`).

    The computed curves take the colour of the case's method.
    """
    figures = {
        "dynamics": dynamics_figure(data.samples, data.exact, case.method),
        "phase": phase_figure(data.samples, data.exact, case.method),
        "force": force_figure(data.samples, case.model, data.off_law, case.method),
    }
    return {kind: figures[kind] for kind in FIGURE_KINDS}
