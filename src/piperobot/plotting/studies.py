"""The study figures: errors in time, force-law residuals, convergence, the design map.

Each function takes the frames a study computed and returns a
:class:`matplotlib.figure.Figure`; nothing is computed here but the layout.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import matplotlib as mpl
import numpy as np
import pandas as pd
from matplotlib.figure import Figure

from piperobot.numerics.model import quasi_static_velocity
from piperobot.plotting.style import (
    BLUE,
    GREEN,
    GREY,
    METHOD_COLORS,
    OCHRE,
    ORANGE,
    PINK,
    PURPLE,
    STYLE,
    TEXT_WIDTH,
    log_axes,
    panels,
    title_above,
)
from piperobot.studies.cases import Residuals, TimeErrors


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
        axes[0].legend(loc="lower left", ncols=len(runs))
        axes[0].annotate(
            title, xy=(0.99, 0.95), xycoords="axes fraction", ha="right", va="top", fontsize=7.0
        )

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
    markers = ["o", "o", "s", "s", "^", "^", "D", "D", "v", "v"]
    colors = [ORANGE, BLUE, OCHRE, GREEN, PURPLE, PINK, GREY]
    with mpl.rc_context(STYLE):
        fig, (ax,) = panels(
            TEXT_WIDTH, 0.42 * TEXT_WIDTH, 1, 1, dict(left=0.1, right=0.985, bottom=0.13, top=0.83)
        )
        log_axes(ax, x=False)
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
        fig, axes = panels(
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
            log_axes(ax)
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
            title_above(ax, label)
        for ax in axes[len(metrics) :]:
            ax.set_visible(False)
        axes[0].legend(loc="lower right", fontsize=6.0)
    return fig


def design_velocity_figure(table: pd.DataFrame) -> Figure:
    """Exact mean velocity against omega, one curve per h_ratio, quasi-static limits drawn.

    Parameters
    ----------
    table : pandas.DataFrame
        The design table (:data:`piperobot.studies.design.DESIGN_COLUMNS`).
    """
    points = table.drop_duplicates(["omega", "h_ratio"])
    colors = [BLUE, ORANGE, GREEN, PURPLE, PINK, GREY]
    with mpl.rc_context(STYLE):
        fig, (ax,) = panels(
            0.62 * TEXT_WIDTH,
            0.45 * TEXT_WIDTH,
            1,
            1,
            dict(left=0.14, right=0.97, bottom=0.13, top=0.97),
        )
        log_axes(ax)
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
        fig, axes = panels(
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
            log_axes(ax)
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
            title_above(ax, rf"$h_2/h_1 = {ratio:g}$")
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
