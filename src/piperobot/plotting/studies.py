"""The study figures: errors in time, residuals, convergence, sensitivity, work-precision, design.

Each function takes the frames a study computed and returns a
:class:`matplotlib.figure.Figure`; nothing is computed here but the layout.
"""

from __future__ import annotations

import math
import re
from collections.abc import Sequence
from typing import Any

import matplotlib as mpl
import numpy as np
import pandas as pd
from matplotlib.figure import Figure

from piperobot.casedata import Residuals, TimeErrors
from piperobot.numerics.model import quasi_static_velocity
from piperobot.plotting.style import (
    GREEN,
    GREY,
    METHOD_COLORS,
    METHOD_MARKERS,
    OCHRE,
    PURPLE,
    SERIES_COLORS,
    SOLVER_COLORS,
    STYLE,
    TEXT_WIDTH,
    TITLE_ROOM,
    XLABEL_ROOM,
    finish,
    legend_above,
    legend_height,
    log_axes,
    margins,
    panels,
    tick_ends,
    title_above,
)


def time_errors_figure(errors: TimeErrors) -> Figure:
    """Errors against the exact solution in time: a) x - x_exact, b) v - v_exact.

    Parameters
    ----------
    errors : TimeErrors
        Per method, the errors at its samples; the exact switch times, marked
        by thin vertical lines; and a case, whose time step is written in a
        corner of the top panel.
    """
    runs, switch_times = errors.by_method, errors.switch_times
    case = errors.case
    if case.steps_per_period:
        title = rf"$T = 2\pi/{case.steps_per_period}$"
    else:
        title = f"$T = {case.time_step:g}$"
    with mpl.rc_context(STYLE):
        fig, axes = panels(
            TEXT_WIDTH,
            1.15,
            2,
            1,
            left=0.6,
            right=0.1,
            bottom=0.38,
            top=legend_height(1, 1),
            hspace=0.3,
        )
        for ax, column, label in zip(
            axes,
            ("x_error", "v_error"),
            (r"$x - x_\mathrm{exact}$", r"$\dot{x} - \dot{x}_\mathrm{exact}$"),
            strict=True,
        ):
            for t_switch in switch_times:
                ax.axvline(t_switch, color="0.85", linewidth=0.5, zorder=0)
            for method, frame in runs.items():
                ax.plot(
                    frame["t"].to_numpy(),
                    frame[column].to_numpy(),
                    color=METHOD_COLORS.get(method, "k"),
                    label=method,
                    zorder=2,
                )
            ax.axhline(0.0, color="0.5", linewidth=0.4, zorder=1)
            ax.set_ylabel(label)
            t_end = max(float(frame["t"].iloc[-1]) for frame in runs.values())
            ax.set_xlim(0.0, t_end)
        axes[-1].set_xlabel("$t$", labelpad=1)
        # above the top panel, where no curve or switch line runs
        axes[0].legend(
            loc="lower left",
            bbox_to_anchor=(0.0, 1.0),
            ncols=len(runs),
            frameon=False,
            borderaxespad=0.2,
        )
        axes[0].annotate(
            title,
            xy=(1.0, 1.0),
            xycoords="axes fraction",
            xytext=(0, 4),
            textcoords="offset points",
            ha="right",
            va="bottom",
            fontsize=7.0,
        )
        finish(fig)
    return fig


def residuals_figure(residuals: Residuals) -> Figure:
    """Force-law residual of every sample against time, on a log axis.

    Parameters
    ----------
    residuals : Residuals
        Per case id, the sample times and |P - 2h v| at them; and the floor
        at or below which a residual counts as on the law (those samples
        are drawn as grey ticks on the dashed line at the floor).
    """
    runs, floor = residuals.by_case, residuals.floor
    series = {label: _method_and_step(label) for label in runs}
    methods = list(dict.fromkeys(method for method, _ in series.values()))
    steps = sorted({n for _, n in series.values()})
    ncols = min(len(runs), 4)
    with mpl.rc_context(STYLE):
        fig, axes = panels(
            TEXT_WIDTH,
            1.2,
            len(methods),
            1,
            share=True,
            left=0.6,
            right=0.1,
            bottom=0.38,
            top=legend_height(len(runs), ncols) + TITLE_ROOM,
            hspace=TITLE_ROOM + 0.1,
        )
        panel = dict(zip(methods, axes, strict=True))
        t_end = 0.0
        for label, (t, residual) in runs.items():
            method, n = series[label]
            ax = panel[method]
            on = residual <= floor
            ax.plot(
                t[~on],
                residual[~on],
                linestyle="none",
                color=METHOD_COLORS.get(method, GREY),
                marker=METHOD_MARKERS.get(method, "o"),
                label=_series_label(method, n),
                zorder=3,
                **_step_marker(steps.index(n), len(steps)),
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
        for method, ax in panel.items():
            log_axes(ax, x=False)
            ax.axhline(floor, color="0.3", linewidth=0.6, linestyle="--", zorder=2)
            ax.set_ylabel(r"$|P - 2h\dot{x}|$")
            title_above(ax, method)
        axes[0].set_xlim(-0.01 * t_end, 1.01 * t_end)
        axes[0].set_ylim(floor / 4, None)
        axes[-1].set_xlabel("$t$", labelpad=1)
        handles = [h for ax in axes for h in ax.get_legend_handles_labels()[0]]
        legend_above(fig, handles, [str(h.get_label()) for h in handles], ncols, handletextpad=0.3)
        axes[0].annotate(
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
        finish(fig)
    return fig


def _method_and_step(label: str) -> tuple[str, int]:
    """Read method and steps per period off a grid case id ``n<steps>-<method>`` (else id, 0)."""
    parsed = re.fullmatch(r"n(\d+)-(.+)", label)
    return (parsed.group(2), int(parsed.group(1))) if parsed else (label, 0)


def _series_label(method: str, steps: int) -> str:
    return f"{method}, $N = {steps}$" if steps else method


def _step_marker(k: int, count: int) -> dict:
    """Size and fill of the marker of the k-th of ``count`` step sizes.

    Open and a size smaller each, the last filled: two step sizes with the
    same residual at the same time draw a dot inside a ring, and neither
    hides the other.
    """
    filled = k == count - 1 and count > 1
    return dict(
        markersize=4.6 - 2.4 * k / max(count - 1, 1),
        markeredgewidth=0.6,
        markerfacecolor=None if filled else "none",
    )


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
        fig, axes = panels(
            TEXT_WIDTH,
            1.6,
            rows,
            cols,
            left=0.55,
            right=0.1,
            bottom=XLABEL_ROOM,
            top=legend_height(4, 4) + TITLE_ROOM,
            wspace=0.6,
            hspace=XLABEL_ROOM + TITLE_ROOM + 0.05,
        )
        for ax, (column, label) in zip(axes, metrics, strict=False):
            log_axes(ax)
            for method, group in errors.groupby("method", sort=False):
                group = group.sort_values("T")
                y = group[column].abs().to_numpy()
                keep = y > 0
                ax.plot(
                    group["T"].to_numpy()[keep],
                    y[keep],
                    marker=METHOD_MARKERS.get(str(method), "o"),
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
            title_above(ax, label)
        for ax in axes[len(metrics) :]:
            ax.set_visible(False)
        legend_above(fig, *axes[0].get_legend_handles_labels(), 4)
        finish(fig)
    return fig


#: Panel titles of the sensitivity figure, by metric.
SENSITIVITY_TITLES = {
    "force_error_origin": "force-law residual at the switches",
    "force_error_later": "force-law residual after the first period",
    "max_abs_x_error": r"largest absolute error in $x$",
    "drift_per_period_error": "drift over the last period, absolute error",
    "crossing_time_error": "switch-time error",
}


def sensitivity_figure(ratios: pd.DataFrame, marked: Sequence[int]) -> Figure:
    """Conventional/improved ratio of each metric against T, log-log, a panel each.

    Parameters
    ----------
    ratios : pandas.DataFrame
        One row per step (:func:`piperobot.studies.sensitivity.sensitivity_ratios`):
        ``T``, ``steps_per_period``, ``commensurate`` and ``<metric>_ratio``.
    marked : sequence of int
        Steps per period marked by vertical dashed lines (the paper's).
    """
    metrics = list(SENSITIVITY_TITLES)
    period = float((ratios["T"] * ratios["steps_per_period"]).iloc[0])
    with mpl.rc_context(STYLE):
        fig, axes = panels(
            TEXT_WIDTH,
            1.4,
            3,
            2,
            left=0.6,
            right=0.1,
            bottom=XLABEL_ROOM,
            top=TITLE_ROOM + 0.05,
            wspace=0.65,
            hspace=XLABEL_ROOM + TITLE_ROOM,
        )
        styles: list[tuple[bool, dict[str, Any]]] = [
            (True, dict(marker="o", color=GREEN, markerfacecolor=GREEN)),
            (False, dict(marker="^", color=PURPLE, markerfacecolor="none")),
        ]
        for ax, metric in zip(axes, metrics, strict=False):
            log_axes(ax)
            for commensurate, style in styles:
                part = ratios[ratios["commensurate"] == commensurate]
                ax.plot(
                    part["T"],
                    part[f"{metric}_ratio"],
                    linestyle="none",
                    markersize=2.6,
                    markeredgewidth=0.6,
                    label="integer $N$" if commensurate else "non-integer $N$",
                    **style,
                )
            # room above the data for the labels of the marked steps, and a
            # ratio of one (no advantage) on the axis where the data come near it
            values = ratios[f"{metric}_ratio"].to_numpy(dtype=float)
            values = values[np.isfinite(values) & (values > 0)]
            if values.size:
                lo, hi = float(values.min()), float(values.max())
                lo = min(lo, 1.0) if lo < 3.0 else lo
                ax.set_ylim(lo / 1.25, hi * (hi / lo) ** 0.1 * 1.05)
                if lo <= 1.0:
                    ax.axhline(1.0, color="0.6", linewidth=0.4, zorder=0)
            for n in marked:
                ax.axvline(period / n, color="0.35", linewidth=0.6, linestyle="--", zorder=0)
                ax.annotate(
                    rf"$2\pi/{n}$",
                    xy=(period / n, 1.0),
                    xycoords=("data", "axes fraction"),
                    xytext=(2, -3),
                    textcoords="offset points",
                    ha="left",
                    va="top",
                    fontsize=6.0,
                    color="0.35",
                )
            ax.set_xlabel("$T$", labelpad=1)
            ax.set_ylabel("conventional / improved")
            title_above(ax, SENSITIVITY_TITLES[metric])
        legend_axis = axes[len(metrics)]
        legend_axis.set_axis_off()
        handles, labels = axes[0].get_legend_handles_labels()
        # in a slot of its own, over no data: no frame
        legend_axis.legend(handles, labels, loc="center", frameon=False)
        finish(fig)
    return fig


def _series_style(integrator: str, method: str, events: bool) -> dict:
    """Style one work-precision series: colour by method or solver, dashed without events."""
    if integrator == "newmark":
        return dict(
            color=METHOD_COLORS[method],
            linestyle="-",
            marker=METHOD_MARKERS[method],
            markerfacecolor=METHOD_COLORS[method],
        )
    if integrator == "newmark-batch":
        # on the single run's points by construction: large open rings drawn
        # over them, so that the series shows
        return dict(
            color=METHOD_COLORS[method],
            linestyle=":",
            marker="o",
            markerfacecolor="none",
            markersize=5.0,
            zorder=3,
        )
    if integrator == "cvode":
        color = SOLVER_COLORS.get(f"CVODE {method}", GREY)
        return dict(color=color, linestyle="-", marker="D", markerfacecolor=color)
    color = SOLVER_COLORS.get(method, GREY)
    return dict(
        color=color,
        linestyle="-" if events else "--",
        marker="^" if events else "v",
        markerfacecolor=color if events else "none",
    )


def workprecision_figure(frame: pd.DataFrame, cost: str, cost_label: str) -> Figure:
    """Error against cost of every series, log-log: max |x error| and |drift error|.

    Parameters
    ----------
    frame : pandas.DataFrame
        The cost or the timings frame of the work-precision study: columns
        ``label``, ``integrator``, ``method``, ``events``,
        ``max_abs_x_error``, ``drift_rel_error`` and ``cost``.
    cost : str
        The column on the horizontal axis (``rhs_calls``,
        ``cpu_seconds_per_case``).
    cost_label : str
        Its axis label.
    """
    entries = frame["label"].nunique()
    with mpl.rc_context(STYLE):
        fig, axes = panels(
            TEXT_WIDTH,
            2.0,
            1,
            2,
            left=0.55,
            right=0.1,
            bottom=XLABEL_ROOM,
            top=legend_height(entries, 4) + TITLE_ROOM,
            wspace=0.6,
        )
        for ax, column, label in zip(
            axes,
            ("max_abs_x_error", "drift_rel_error"),
            (
                r"largest absolute error in $x$",
                "drift over the last period, absolute relative error",
            ),
            strict=True,
        ):
            log_axes(ax)
            for name, series in frame.groupby("label", sort=False):
                first = series.iloc[0]
                style = _series_style(first["integrator"], first["method"], bool(first["events"]))
                order = series.sort_values(cost)
                y = order[column].abs().to_numpy()
                keep = y > 0
                ax.plot(
                    order[cost].to_numpy()[keep],
                    y[keep],
                    markeredgewidth=0.5,
                    linewidth=0.7,
                    # 10000 as 10,000, as the text writes it
                    label=re.sub(r"\d{5,}", lambda m: f"{int(m.group()):,}", str(name)),
                    **{"markersize": 2.4, **style},
                )
            ax.set_xlabel(cost_label, labelpad=1)
            title_above(ax, label)
        handles, labels = axes[0].get_legend_handles_labels()
        legend_above(fig, handles, labels, 4, handlelength=2.4, fontsize=7.0)
        finish(fig)
    return fig


#: A quasi-static limit above this many times the highest curve of its panel is
#: written in the panel's corner instead of drawn, so that the curves keep the panel.
QUASI_STATIC_ROOM = 1.5


def design_velocity_figure(table: pd.DataFrame) -> Figure:
    """Exact mean velocity against omega, a panel per forcing, one curve per h_ratio.

    The constant-forcing panel also draws each curve's quasi-static limit,
    dashed, or where it lies above :data:`QUASI_STATIC_ROOM` times the
    panel's highest curve, writes its value in the panel's corner.

    Parameters
    ----------
    table : pandas.DataFrame
        The design table (:data:`piperobot.studies.design.DESIGN_COLUMNS`).
    """
    points = table.drop_duplicates(["forcing", "omega", "h_ratio"])
    forcings = list(dict.fromkeys(points["forcing"]))
    titles = {"constant": "constant amplitude $f$", "unbalance": r"unbalance, $f\omega^2$"}
    entries = points["h_ratio"].nunique() + int("constant" in forcings)
    with mpl.rc_context(STYLE):
        fig, axes = panels(
            TEXT_WIDTH,
            2.0,
            1,
            len(forcings),
            left=0.55,
            right=0.1,
            bottom=XLABEL_ROOM,
            top=legend_height(entries, 3) + TITLE_ROOM,
            wspace=0.65,
        )
        for ax, forcing in zip(axes, forcings, strict=True):
            log_axes(ax)
            part = points[points["forcing"] == forcing]
            highest = float(part["mean_velocity_exact"].max())
            above = 0
            for k, (ratio, group) in enumerate(part.groupby("h_ratio", sort=True)):
                color = SERIES_COLORS[k % len(SERIES_COLORS)]
                group = group.sort_values("omega")
                ax.plot(
                    group["omega"],
                    group["mean_velocity_exact"],
                    color=color,
                    label=rf"$h_2/h_1 = {ratio:g}$",
                )
                first = group.iloc[0]
                limit = quasi_static_velocity(first.f, first.h1, first.h2)
                if forcing != "constant" or not (math.isfinite(limit) and limit > 0):
                    continue
                if limit <= QUASI_STATIC_ROOM * highest:
                    ax.axhline(limit, color=color, linewidth=0.6, linestyle="--", alpha=0.8)
                else:
                    # far above the curves: named in the corner, so that the
                    # curves keep the panel
                    ax.annotate(
                        rf"limit {limit:.3g} $\uparrow$",
                        xy=(0.97, 0.96 - 0.08 * above),
                        xycoords="axes fraction",
                        ha="right",
                        va="top",
                        fontsize=6.0,
                        color=color,
                    )
                    above += 1
            ax.set_xlabel(r"$\omega$", labelpad=1)
            ax.set_ylabel(r"mean velocity (drift per period $\times\,\omega/2\pi$)")
            title_above(ax, titles.get(forcing, forcing))
        handles, labels = axes[0].get_legend_handles_labels()
        if "constant" in forcings:
            handles.append(mpl.lines.Line2D([], [], color="0.4", linewidth=0.6, linestyle="--"))
            labels.append(r"quasi-static limit, $\omega \to 0$")
        # above the panels: the curves and the dashed limits cross every corner
        legend_above(fig, handles, labels, 3, handlelength=1.8)
        finish(fig)
    return fig


def design_error_figure(table: pd.DataFrame, spacing: str = "log") -> Figure:
    """Signed relative error of the drift over the last period against omega, a panel per h_ratio.

    The constant-forcing rows are drawn where the table has them (from rest
    the unbalance rows have the same relative errors); markers only on a
    grid of at most 100 frequencies. The error keeps its sign on a
    symmetric-log axis (linear within 1/1000 of the largest size), so a
    change of sign crosses zero instead of dipping on a log axis. The omega
    axis follows ``spacing`` (``log`` or ``linear``, the map's) and is
    ticked at the map's two ends. With an odd number of ratios above one,
    the legend takes the panel that would be empty.
    """
    forcing = "constant" if (table["forcing"] == "constant").any() else table["forcing"].iloc[0]
    table = table[table["forcing"] == forcing]
    ratios = sorted(table["h_ratio"].unique())
    cols = 2 if len(ratios) > 1 else 1
    rows = -(-len(ratios) // cols)
    spare = rows * cols > len(ratios)
    styles = ["-", "--", ":", "-."]
    dense = table["omega"].nunique() > 100
    entries = len(table.drop_duplicates(["method", "steps_per_period"]))
    ncols = min(entries, 4)
    percent = 100.0 * table["drift_rel_error"].to_numpy(dtype=float)
    largest = float(np.nanmax(np.abs(percent))) if percent.size else 1.0
    linthresh = 10.0 ** (math.floor(math.log10(largest)) - 3) if largest > 0 else 1.0
    ends = (float(table["omega"].min()), float(table["omega"].max()))
    with mpl.rc_context(STYLE):
        fig, axes = panels(
            TEXT_WIDTH,
            1.55,
            rows,
            cols,
            left=0.6,
            right=0.1,
            bottom=XLABEL_ROOM,
            top=(0.0 if spare else legend_height(entries, ncols)) + TITLE_ROOM,
            wspace=0.65,
            hspace=XLABEL_ROOM + TITLE_ROOM + 0.05,
        )
        steps = sorted(table["steps_per_period"].unique())
        for ax, ratio in zip(axes, ratios, strict=False):
            part = table[table["h_ratio"] == ratio]
            log_axes(ax, x=spacing == "log", y=False)
            ax.set_yscale("symlog", linthresh=linthresh, linscale=0.5)
            ax.axhline(0.0, color="0.5", linewidth=0.4, zorder=1)
            # colour: the method, as in the other figures; line style: the step
            for (method, n), group in part.groupby(["method", "steps_per_period"], sort=False):
                group = group.sort_values("omega")
                ax.plot(
                    group["omega"],
                    100.0 * group["drift_rel_error"],
                    color=METHOD_COLORS.get(method, "k"),
                    linestyle=styles[steps.index(n) % len(styles)],
                    marker="none" if dense else METHOD_MARKERS.get(method, "o"),
                    markersize=1.6,
                    linewidth=0.6,
                    label=f"{method}, $N = {n}$",
                )
            ax.set_xlim(*ends)
            title_above(ax, rf"$h_2/h_1 = {ratio:g}$")
            ax.set_xlabel(r"$\omega$", labelpad=1)
            ax.set_ylabel("drift error (%)")
        handles, labels = axes[0].get_legend_handles_labels()
        if spare:
            legend_axis = axes[len(ratios)]
            legend_axis.set_axis_off()
            legend_axis.legend(handles, labels, loc="center", frameon=False)
        else:
            legend_above(fig, handles, labels, ncols, handlelength=2.4)
        for ax in axes[len(ratios) + int(spare) :]:
            ax.set_visible(False)
        finish(fig)
        for ax in axes[: len(ratios)]:
            tick_ends(ax.xaxis, ends)
            # the symmetric-log ticks as plain numbers: 0.1, 1, -0.01
            locs = ax.yaxis.get_majorticklocs()
            labels = [f"{v:g}".replace("-", "\N{MINUS SIGN}") for v in locs]
            ax.yaxis.set_major_formatter(mpl.ticker.FixedFormatter(labels))
    return fig


def sawtooth_figure(offsets: pd.DataFrame) -> Figure:
    """Draw the drift errors and the switches' places in their steps against omega.

    A column per number of steps per period: on top the relative drift
    error of both methods (per cent), below the offsets of the last switch
    into each phase inside its conventional step.

    Parameters
    ----------
    offsets : pandas.DataFrame
        :func:`piperobot.studies.design.switch_offsets`.
    """
    steps = sorted(offsets["steps_per_period"].unique())
    with mpl.rc_context(STYLE):
        inches = dict(
            left=0.55,
            right=0.1,
            bottom=XLABEL_ROOM,
            top=legend_height(4, 4) + TITLE_ROOM,
            wspace=0.65,
            hspace=0.1,
        )
        height = inches["bottom"] + inches["top"] + inches["hspace"] + 1.55 + 1.2
        fig = Figure(figsize=(TEXT_WIDTH, height))
        grid = fig.add_gridspec(
            2,
            len(steps),
            height_ratios=(1.55, 1.2),
            **margins(TEXT_WIDTH, height, 2, len(steps), **inches),
        )
        for k, n in enumerate(steps):
            part = offsets[offsets["steps_per_period"] == n].sort_values("omega")
            top = fig.add_subplot(grid[0, k])
            bottom = fig.add_subplot(grid[1, k], sharex=top)
            for method in ("conventional", "improved"):
                top.plot(
                    part["omega"],
                    100.0 * part[f"{method}_error"],
                    color=METHOD_COLORS[method],
                    linewidth=0.7,
                    label=method,
                )
            top.axhline(0.0, color="0.5", linewidth=0.4)
            top.set_xscale("log")
            top.tick_params(labelbottom=False)
            top.set_ylabel("drift error (%)")
            title_above(top, f"$N = {n}$")
            for phase, marker in (("backward", "s"), ("forward", "o")):
                bottom.plot(
                    part["omega"],
                    part[f"offset_{phase}"],
                    linestyle="none",
                    marker=marker,
                    markersize=1.4,
                    color=GREY if phase == "backward" else OCHRE,
                    label=f"switch into the {phase} phase",
                )
            bottom.set_ylim(0.0, 1.0)
            bottom.set_xlabel(r"$\omega$", labelpad=1)
            bottom.set_ylabel("offset in its step")
            if k == 0:
                handles = [*top.get_legend_handles_labels()[0]]
                handles += bottom.get_legend_handles_labels()[0]
        legend_above(fig, handles, [str(h.get_label()) for h in handles], 4, markerscale=2.0)
        finish(fig)
    return fig
