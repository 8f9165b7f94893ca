# The figure code of the pipeline before the print-quality and speed work
# (commit 2eec924, src/piperobot/plotting.py), kept as the reference that
# benchmarks/bench_figures.py times the figures against. Only its imports are
# changed, to the package's present module paths. Not part of the package.
# ruff: noqa
# mypy: ignore-errors
"""Figures: data in, :class:`matplotlib.figure.Figure` out, in one shared style.

The three figures of a case follow the paper's panels (dynamics, phase
trajectories, force against velocity); the study figures compare the
methods with the exact solution. :func:`save_figure` writes PDF and PNG
with no date or version that would change from run to run.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from pathlib import Path

import matplotlib as mpl
import numpy as np
import pandas as pd
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.backends.backend_pdf import FigureCanvasPdf
from matplotlib.figure import Figure

from piperobot.config import Case, ModelParams
from piperobot.numerics.exact import exact_samples, solve_exact
from piperobot.metrics import errors_in_time, force_law_residual
from piperobot.numerics.model import quasi_static_velocity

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
    "savefig.dpi": 200,  # the PNGs are for screens (the HTML report); the PDFs are vector
    "pdf.fonttype": 42,
    "svg.hashsalt": "piperobot",
}
#: Full text width of a journal page, in inches.
TEXT_WIDTH = 6.3
LINE_COLOR = "#1f3b73"
EXACT_COLOR = "#b9b9b9"
LAW_COLOR = "#e8a0a0"
CROSSING_COLOR = "#d95f02"
OFF_LAW_COLOR = "#a50f15"
METHOD_COLORS = {"conventional": "#d95f02", "improved": "#1f3b73"}
#: A sample lies on the friction law when |P - 2h v| is at most this fraction
#: of the largest |P| of its run: rounding leaves about 1e-16 of it, the
#: smallest defect of a switch in the studies is about 1e-6.
ON_LAW_RTOL = 1e-9
#: Samples per period of the exact curves drawn under the computed ones.
EXACT_POINTS_PER_PERIOD = 400


def _panels(width: float, height: float, rows: int, cols: int, margins: dict):
    """Make a figure with a fixed grid of axes (fixed margins draw fast)."""
    fig = Figure(figsize=(width, height))
    axes = fig.subplots(rows, cols, squeeze=False, gridspec_kw=margins)
    return fig, list(axes.flat)


def _caption(ax, caption: str, offset: float = -24) -> None:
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


def _title(ax, text: str, size: float | None = None) -> None:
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


def _log_axes(ax, x: bool = True, y: bool = True) -> None:
    """Log scales without minor ticks (they would take most of the drawing time)."""
    if x:
        ax.set_xscale("log")
    if y:
        ax.set_yscale("log")
    ax.minorticks_off()


def _exact_under(ax, x: np.ndarray, y: np.ndarray) -> None:
    """Draw the exact curve, wide and light, under the computed one."""
    ax.plot(x, y, color=EXACT_COLOR, linewidth=2.2, solid_capstyle="round", zorder=1)


def dynamics_figure(samples: pd.DataFrame, exact: pd.DataFrame | None = None) -> Figure:
    """Four panels against time: a) x, b) v, c) a, d) v*a.

    Parameters
    ----------
    samples : pandas.DataFrame
        Computed samples (columns of spec section 4).
    exact : pandas.DataFrame, optional
        Exact samples on a fine grid, drawn wide and light underneath.
    """
    panels = [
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
        fig, axes = _panels(
            TEXT_WIDTH,
            0.62 * TEXT_WIDTH,
            2,
            2,
            dict(left=0.075, right=0.985, bottom=0.125, top=0.95, wspace=0.2, hspace=0.62),
        )
        for ax, (column, caption, ylabel) in zip(axes, panels, strict=True):
            if exact is not None:
                _exact_under(ax, exact["t"].to_numpy(), exact[column].to_numpy())
            ax.plot(t, samples[column].to_numpy(), color=LINE_COLOR, zorder=2)
            ax.set_xlim(t[0], t[-1])
            ax.set_xlabel("$t$", labelpad=1)
            ax.set_ylabel(ylabel, labelpad=2)
            _caption(ax, caption)
        if exact is not None:
            _exact_legend(fig)
    return fig


def _exact_legend(fig: Figure) -> None:
    handles = [
        mpl.lines.Line2D([], [], color=LINE_COLOR, linewidth=0.8),
        mpl.lines.Line2D([], [], color=EXACT_COLOR, linewidth=2.2),
    ]
    fig.legend(
        handles,
        ["computed", "exact"],
        loc="upper center",
        ncols=2,
        bbox_to_anchor=(0.5, 1.0),
        handlelength=2.5,
    )


def phase_figure(samples: pd.DataFrame, exact: pd.DataFrame | None = None) -> Figure:
    """Three phase trajectories: a) v(x), b) a(v), c) v*a(x); exact ones underneath."""
    panels = [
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
        fig, axes = _panels(
            TEXT_WIDTH,
            0.38 * TEXT_WIDTH,
            1,
            3,
            dict(left=0.07, right=0.99, bottom=0.28, top=0.9, wspace=0.32),
        )
        for ax, (xcol, ycol, caption, xlabel, ylabel) in zip(axes, panels, strict=True):
            if exact is not None:
                _exact_under(ax, exact[xcol].to_numpy(), exact[ycol].to_numpy())
            ax.plot(samples[xcol].to_numpy(), samples[ycol].to_numpy(), color=LINE_COLOR, zorder=2)
            ax.set_xlabel(xlabel, labelpad=1)
            ax.set_ylabel(ylabel, labelpad=2)
            _caption(ax, caption)
        if exact is not None:
            _exact_legend(fig)
    return fig


def off_law(residual: np.ndarray, force: np.ndarray) -> np.ndarray:
    """Which samples leave the friction law (see :data:`ON_LAW_RTOL`)."""
    scale = float(np.max(np.abs(force))) if len(force) else 0.0
    return residual > ON_LAW_RTOL * (scale or 1.0)


def force_figure(samples: pd.DataFrame, model: ModelParams, residual: np.ndarray) -> Figure:
    """Friction force P against velocity, the law (2) underneath, an inset at the origin.

    Parameters
    ----------
    samples : pandas.DataFrame
        Computed samples.
    model : ModelParams
        The model, for the two branches of the law.
    residual : ndarray, shape (n,)
        |P - 2h v| per sample (:func:`piperobot.metrics.force_law_residual`).

    Notes
    -----
    The samples are points joined in time order. The law P = 2 h2 v (v > 0),
    2 h1 v (v < 0) is drawn wide and light under them, so both stay visible;
    samples off the law are marked with crosses, the zero-velocity points of
    the improved method with circles. The inset spans every off-law sample.
    """
    v = samples["v"].to_numpy()
    force = samples["P"].to_numpy()
    crossing = samples["crossing"].to_numpy()
    off = off_law(residual, force)
    with mpl.rc_context(STYLE):
        fig, (ax,) = _panels(
            0.55 * TEXT_WIDTH,
            0.47 * TEXT_WIDTH,
            1,
            1,
            dict(left=0.14, right=0.975, bottom=0.12, top=0.975),
        )
        ax.set_xlabel(r"$\dot{x}$")
        ax.set_ylabel("$P$")
        _draw_force(ax, v, force, crossing, off, model, v.min(), v.max())
        ax.axhline(0.0, color="0.6", linewidth=0.4, zorder=0)
        ax.axvline(0.0, color="0.6", linewidth=0.4, zorder=0)
        ax.legend(loc="upper left", handlelength=1.8)
        (v_lo, v_hi), (p_lo, p_hi) = _inset_limits(v, force, off, model)
        inset = ax.inset_axes((0.6, 0.07, 0.37, 0.37))
        _draw_force(inset, v, force, crossing, off, model, v_lo, v_hi)
        inset.axhline(0.0, color="0.6", linewidth=0.4, zorder=0)
        inset.axvline(0.0, color="0.6", linewidth=0.4, zorder=0)
        inset.set_xlim(v_lo, v_hi)
        inset.set_ylim(p_lo, p_hi)
        inset.tick_params(labelsize=5.5)
        _title(inset, "near the origin", 6.0)
        ax.indicate_inset_zoom(inset, edgecolor="0.4", linewidth=0.5)
    return fig


def _inset_limits(v, force, off, model: ModelParams):
    """Velocity and force ranges that hold the origin and every off-law sample."""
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
    return (v_lo, v_hi), (p_lo - pad, p_hi + pad)


def _draw_force(ax, v, force, crossing, off, model: ModelParams, v_min, v_max) -> None:
    backward, forward = np.array([min(v_min, 0.0), 0.0]), np.array([0.0, max(v_max, 0.0)])
    law = {"color": LAW_COLOR, "linewidth": 2.6, "solid_capstyle": "butt", "zorder": 1}
    ax.plot(forward, 2 * model.h2 * forward, label="law (2)", **law)
    ax.plot(backward, 2 * model.h1 * backward, **law)
    ax.plot(
        v,
        force,
        color=LINE_COLOR,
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
            markersize=3.2,
            markerfacecolor="none",
            markeredgecolor=CROSSING_COLOR,
            markeredgewidth=0.6,
            label="zero-velocity points",
            zorder=3,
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


def error_figure(
    runs: Mapping[str, tuple[pd.DataFrame, pd.DataFrame]], switch_times: np.ndarray, title: str
) -> Figure:
    """Errors against the exact solution in time: a) x - x_exact, b) v - v_exact.

    Parameters
    ----------
    runs : dict of str to (samples, errors)
        Per method: its samples and a frame with columns ``t``, ``x_error``,
        ``v_error``.
    switch_times : ndarray
        Exact switch times, marked by thin vertical lines.
    title : str
        What the runs share (e.g. the time step), in a corner of the top panel.
    """
    with mpl.rc_context(STYLE):
        fig, axes = _panels(
            TEXT_WIDTH,
            0.47 * TEXT_WIDTH,
            2,
            1,
            dict(left=0.1, right=0.985, bottom=0.11, top=0.97, hspace=0.25),
        )
        for ax, column, label in zip(
            axes,
            ("x_error", "v_error"),
            (r"$x - x_\mathrm{exact}$", r"$\dot{x} - \dot{x}_\mathrm{exact}$"),
            strict=True,
        ):
            for t_switch in switch_times:
                ax.axvline(t_switch, color="0.85", linewidth=0.5, zorder=0)
            for method, (_, errors) in runs.items():
                ax.plot(
                    errors["t"].to_numpy(),
                    errors[column].to_numpy(),
                    color=METHOD_COLORS.get(method, "k"),
                    label=method,
                    zorder=2,
                )
            ax.axhline(0.0, color="0.5", linewidth=0.4, zorder=1)
            ax.set_ylabel(label)
            t_end = max(float(errors["t"].iloc[-1]) for _, errors in runs.values())
            ax.set_xlim(0.0, t_end)
        axes[-1].set_xlabel("$t$", labelpad=1)
        axes[0].legend(loc="lower left", ncols=len(runs))
        axes[0].annotate(
            title, xy=(0.99, 0.95), xycoords="axes fraction", ha="right", va="top", fontsize=7.0
        )

    return fig


def residual_figure(runs: Mapping[str, tuple[np.ndarray, np.ndarray]], floor: float) -> Figure:
    """Force-law residual of every sample against time, on a log axis.

    Parameters
    ----------
    runs : dict of str to (t, residual)
        Per case id: the sample times and |P - 2h v| at them.
    floor : float
        Residuals at or below it count as on the law; those samples are
        drawn as grey ticks on the dashed line at ``floor``.
    """
    markers = ["o", "o", "s", "s", "^", "^", "D", "D", "v", "v"]
    colors = ["#d95f02", "#1f3b73", "#a6761d", "#1b9e77", "#7570b3", "#e7298a", "#666666"]
    with mpl.rc_context(STYLE):
        fig, (ax,) = _panels(
            TEXT_WIDTH, 0.42 * TEXT_WIDTH, 1, 1, dict(left=0.1, right=0.985, bottom=0.13, top=0.83)
        )
        _log_axes(ax, x=False)
        ax.axhline(floor, color="0.3", linewidth=0.6, linestyle="--", zorder=2)
        t_end = 0.0
        for k, (label, (t, residual)) in enumerate(runs.items()):
            on = residual <= floor
            color = colors[k % len(colors)]
            ax.plot(
                t[~on],
                residual[~on],
                linestyle="none",
                marker=markers[k % len(markers)],
                markersize=2.8,
                # every other case filled, so that neighbours in colour still differ
                markerfacecolor=color if k % 2 else "none",
                markeredgewidth=0.6,
                color=color,
                label=label,
                zorder=3,
            )
            ax.plot(
                t[on],
                np.full(on.sum(), floor),
                linestyle="none",
                marker="|",
                markersize=2.5,
                markeredgewidth=0.25,
                color="0.75",
                zorder=1,
            )
            t_end = max(t_end, float(t[-1]))
        ax.set_xlim(-0.01 * t_end, 1.01 * t_end)
        ax.set_ylim(floor / 4, None)
        ax.set_xlabel("$t$", labelpad=1)
        ax.set_ylabel(r"$|P - 2h\dot{x}|$")
        ax.legend(
            loc="lower center",
            bbox_to_anchor=(0.5, 1.0),
            ncols=min(len(runs), 4),
            handletextpad=0.3,
        )
        ax.annotate(
            "on the law (at most $10^{-9}$ of the largest $|P|$): grey ticks on the dashed line",
            xy=(0.99, floor),
            xycoords=("axes fraction", "data"),
            xytext=(0, 3),
            textcoords="offset points",
            ha="right",
            va="bottom",
            fontsize=6.0,
            color="0.35",
        )
    return fig


def convergence_figure(errors: pd.DataFrame, metrics: Sequence[tuple[str, str]]) -> Figure:
    """Errors against the time step, log-log, both methods, reference slopes 1 and 2.

    Parameters
    ----------
    errors : pandas.DataFrame
        One row per (steps_per_period, method): columns ``T``, ``method`` and
        the metrics.
    metrics : sequence of (column, label)
        The metrics to draw, one panel each.
    """
    cols = 2
    rows = -(-len(metrics) // cols)
    with mpl.rc_context(STYLE):
        fig, axes = _panels(
            TEXT_WIDTH,
            0.36 * TEXT_WIDTH * rows,
            rows,
            cols,
            dict(
                left=0.1,
                right=0.985,
                bottom=0.1 / rows,
                top=1 - 0.06 / rows,
                wspace=0.3,
                hspace=0.45,
            ),
        )
        for ax, (column, label) in zip(axes, metrics, strict=False):
            _log_axes(ax)
            for method, group in errors.groupby("method", sort=False):
                group = group.sort_values("T")
                y = group[column].abs().to_numpy()
                keep = y > 0
                ax.plot(
                    group["T"].to_numpy()[keep],
                    y[keep],
                    marker="o",
                    markersize=2.6,
                    color=METHOD_COLORS.get(method, "k"),
                    label=method,
                )
            T = np.sort(errors["T"].unique())
            anchor = errors[column].abs()
            anchor = (
                float(np.exp(np.mean(np.log(anchor[anchor > 0])))) if (anchor > 0).any() else 1.0
            )
            middle = float(np.exp(np.mean(np.log(T))))
            for order, style in ((1, ":"), (2, "--")):
                ax.plot(
                    T,
                    anchor * (T / middle) ** order,
                    color="0.45",
                    linewidth=0.6,
                    linestyle=style,
                    label=f"slope {order}",
                )
            ax.set_xlabel("$T$", labelpad=1)
            _title(ax, label)
        for ax in axes[len(metrics) :]:
            ax.set_visible(False)
        axes[0].legend(loc="lower right", fontsize=6.0)
    return fig


def design_velocity_figure(table: pd.DataFrame) -> Figure:
    """Exact mean velocity against omega, one curve per h_ratio, quasi-static limits drawn.

    Parameters
    ----------
    table : pandas.DataFrame
        The design table (:data:`piperobot.design.DESIGN_COLUMNS`).
    """
    points = table.drop_duplicates(["omega", "h_ratio"])
    colors = ["#1f3b73", "#d95f02", "#1b9e77", "#7570b3", "#e7298a", "#666666"]
    with mpl.rc_context(STYLE):
        fig, (ax,) = _panels(
            0.62 * TEXT_WIDTH,
            0.45 * TEXT_WIDTH,
            1,
            1,
            dict(left=0.14, right=0.97, bottom=0.13, top=0.97),
        )
        _log_axes(ax)
        for k, (ratio, group) in enumerate(points.groupby("h_ratio", sort=True)):
            color = colors[k % len(colors)]
            ax.plot(
                group["omega"],
                group["mean_velocity_exact"],
                color=color,
                marker="o",
                markersize=1.6,
                label=rf"$h_2/h_1 = {ratio:g}$",
            )
            first = group.iloc[0]
            limit = quasi_static_velocity(first.f, first.h1, first.h2)
            if math.isfinite(limit) and limit > 0:
                ax.axhline(limit, color=color, linewidth=0.6, linestyle="--", alpha=0.8)
        ax.set_xlabel(r"$\omega$", labelpad=1)
        ax.set_ylabel(r"mean velocity (drift per period $\times\,\omega/2\pi$)")
        handles, labels = ax.get_legend_handles_labels()
        handles.append(mpl.lines.Line2D([], [], color="0.4", linewidth=0.6, linestyle="--"))
        labels.append(r"quasi-static limit, $\omega \to 0$")
        ax.legend(handles, labels, loc="upper right", handlelength=1.8)
    return fig


def design_error_figure(table: pd.DataFrame) -> Figure:
    """Relative error of the drift over the last period against omega, a panel per h_ratio."""
    ratios = sorted(table["h_ratio"].unique())
    cols = 2 if len(ratios) > 1 else 1
    rows = -(-len(ratios) // cols)
    height = 2.0 * rows + 0.55
    styles = ["-", "--", ":", "-."]
    markers = {"conventional": "s", "improved": "o"}
    with mpl.rc_context(STYLE):
        fig, axes = _panels(
            TEXT_WIDTH,
            height,
            rows,
            cols,
            dict(
                left=0.1,
                right=0.985,
                bottom=0.4 / height,
                top=1 - 0.5 / height,
                wspace=0.25,
                hspace=0.45,
            ),
        )
        steps = sorted(table["steps_per_period"].unique())
        for ax, ratio in zip(axes, ratios, strict=False):
            part = table[table["h_ratio"] == ratio]
            _log_axes(ax)
            # colour: the method, as in the other figures; line style: the step
            for (method, n), group in part.groupby(["method", "steps_per_period"], sort=False):
                ax.plot(
                    group["omega"],
                    100.0 * group["drift_rel_error"].abs(),
                    color=METHOD_COLORS.get(method, "k"),
                    linestyle=styles[steps.index(n) % len(styles)],
                    marker=markers.get(method, "o"),
                    markersize=1.6,
                    linewidth=0.6,
                    label=f"{method}, $N = {n}$",
                )
            _title(ax, rf"$h_2/h_1 = {ratio:g}$")
            ax.set_xlabel(r"$\omega$", labelpad=1)
            ax.set_ylabel(r"$|$drift error$|$ (%)")
        for ax in axes[len(ratios) :]:
            ax.set_visible(False)
        handles, labels = axes[0].get_legend_handles_labels()
        fig.legend(
            handles,
            labels,
            loc="upper center",
            ncols=min(len(labels), 4),
            bbox_to_anchor=(0.5, 1.0),
            handlelength=2.4,
        )
    return fig


def case_figures(samples: pd.DataFrame, case: Case) -> dict[str, Figure]:
    """Draw the three figures of a case, the exact solution drawn under the computed one."""
    exact = exact_samples(solve_exact(case.model, case.t_end), EXACT_POINTS_PER_PERIOD)
    residual = force_law_residual(case.model, samples)
    return {
        "dynamics": dynamics_figure(samples, exact),
        "phase": phase_figure(samples, exact),
        "force": force_figure(samples, case.model, residual),
    }


def errors_figure(runs: Sequence[tuple[pd.DataFrame, Case]]) -> Figure:
    """:func:`error_figure` of runs that share their model and time step."""
    cases = [case for _, case in runs]
    exact = solve_exact(cases[0].model, max(c.t_end for c in cases))
    by_method = {case.method: (s, errors_in_time(s, exact)) for s, case in runs}
    T = cases[0].time_step
    step = (
        rf"$T = 2\pi/{cases[0].steps_per_period}$" if cases[0].steps_per_period else f"$T = {T:g}$"
    )
    return error_figure(by_method, exact.switch_times, step)


def residuals_figure(runs: Mapping[str, tuple[pd.DataFrame, Case]]) -> Figure:
    """:func:`residual_figure` of several cases, with the floor of :data:`ON_LAW_RTOL`."""
    residuals = {
        case_id: (s["t"].to_numpy(), force_law_residual(case.model, s))
        for case_id, (s, case) in runs.items()
    }
    scale = max(float(np.max(np.abs(s["P"].to_numpy()))) for s, _ in runs.values())
    return residual_figure(residuals, ON_LAW_RTOL * (scale or 1.0))


def save_figure(fig: Figure, pdf_path: str | Path, png_path: str | Path) -> None:
    """Write ``fig`` as PDF and PNG with fixed metadata (byte-reproducible)."""
    with mpl.rc_context(STYLE):
        FigureCanvasPdf(fig).print_figure(
            pdf_path, metadata={"CreationDate": None, "Creator": "piperobot", "Producer": None}
        )
        FigureCanvasAgg(fig).print_figure(png_path, metadata={"Software": None})
