"""The figure of a sweep: its cases' errors against one swept axis.

A column per error (the drift per period, the largest displacement error,
the force-law residual at the switches) and, where both methods ran, one of
their conventional/improved ratios; a row per combination of the sweep's
other swept values.
"""

from __future__ import annotations

from collections.abc import Sequence

import matplotlib as mpl
import numpy as np
import pandas as pd
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from piperobot.plotting.style import (
    GREY,
    METHOD_COLORS,
    METHOD_MARKERS,
    SERIES_COLORS,
    STYLE,
    TEXT_WIDTH,
    TITLE_ROOM,
    XLABEL_ROOM,
    finish,
    legend_above,
    legend_height,
    log_axes,
    panels,
    tick_ends,
    title_above,
)

#: The errors a sweep's figure draws, by metric column, with their titles.
SWEEP_METRICS = {
    "drift_per_period_error": "drift per period: absolute error",
    "max_abs_x_error": r"largest $|x - x_\mathrm{exact}|$",
    "force_error_origin": "force-law residual at the switches",
}
#: The short names of the errors in the legend of their ratios.
RATIO_LABELS = {
    "drift_per_period_error": "drift",
    "max_abs_x_error": "largest $x$ error",
    "force_error_origin": "residual at the switches",
}
#: How each swept axis is written on the figure.
AXIS_LABELS = {
    "omega": r"$\omega$",
    "f": "$f$",
    "h1": "$h_1$",
    "h2": "$h_2$",
    "x0": "$x_0$",
    "v0": "$v_0$",
    "T": "$T$",
    "steps_per_period": "$N$",
    "periods": "periods",
}
#: Line styles of the time steps of a series, in the order of the sweep.
STEP_STYLES = ("-", "--", ":", "-.")


def method_ratios(frame: pd.DataFrame, keys: Sequence[str]) -> pd.DataFrame:
    """Divide each conventional error by the improved one where both ran at the same ``keys``.

    Parameters
    ----------
    frame : pandas.DataFrame
        One row per case: the columns ``keys``, ``method`` and those of
        :data:`SWEEP_METRICS`.
    keys : sequence of str
        The columns that must agree (every swept axis but the method).

    Returns
    -------
    pandas.DataFrame
        The columns ``keys`` and ``<metric>_ratio``, one row per pair, in the
        order of the conventional rows.
    """
    metrics = list(SWEEP_METRICS)
    absolute = frame[[*keys, "method", *metrics]].copy()
    absolute[metrics] = absolute[metrics].abs()
    pair = pd.merge(
        absolute[absolute["method"] == "conventional"],
        absolute[absolute["method"] == "improved"],
        on=list(keys),
        suffixes=("_c", "_i"),
    )
    for metric in metrics:
        pair[f"{metric}_ratio"] = pair[f"{metric}_c"] / pair[f"{metric}_i"]
    return pair[[*keys, *(f"{m}_ratio" for m in metrics)]]


def _value_text(name: str, value: object) -> str:
    text = f"{value:.4g}" if isinstance(value, float) else str(value)
    return f"{text} periods" if name == "periods" else f"{AXIS_LABELS.get(name, name)} = {text}"


def _drawn(ax, x: np.ndarray, y: np.ndarray, **style) -> None:
    """Plot the finite, positive points of (x, y) in the order of x (a log axis shows no zero)."""
    keep = np.isfinite(y) & (y > 0)
    order = np.argsort(x[keep], kind="stable")
    ax.plot(x[keep][order], y[keep][order], **style)


def sweep_figure(
    frame: pd.DataFrame, x: str, panel_axes: Sequence[str], step: str, log_x: bool
) -> Figure:
    """Errors of a sweep's cases against the swept axis ``x``.

    Parameters
    ----------
    frame : pandas.DataFrame
        One row per case: the parameter columns of
        :data:`piperobot.metrics.PARAMETER_COLUMNS` and the metrics.
    x : str
        The column drawn along the horizontal axis (``omega``, ``f``, ...).
    panel_axes : sequence of str
        The other swept columns: a row of panels per combination of their values.
    step : str
        The time-step column, ``steps_per_period`` or ``T``: a series per
        value (and method) unless it is ``x``.
    log_x : bool
        Whether ``x`` is drawn on a log scale (a log-spaced range, a time step).

    Returns
    -------
    matplotlib.figure.Figure
        A row per combination of ``panel_axes`` (one without them), a column
        per error and, where both methods ran, one of their ratios; the
        series in the legend above.
    """
    steps = [] if step == x else list(dict.fromkeys(frame[step]))
    methods = [m for m in METHOD_COLORS if m in set(frame["method"])]
    ratios = len(methods) == 2
    combos = list(dict.fromkeys(map(tuple, frame[list(panel_axes)].to_numpy()))) or [()]
    cols = len(SWEEP_METRICS) + int(ratios)
    legend_entries = len(methods) * max(len(steps), 1) + (len(SWEEP_METRICS) if ratios else 0)
    legend_cols = 4
    keys = [c for c in (x, *panel_axes, *([step] if steps else [])) if c]
    with mpl.rc_context(STYLE):
        fig, axes = panels(
            TEXT_WIDTH,
            1.25,
            len(combos),
            cols,
            left=0.5,
            right=0.3 if panel_axes else 0.1,
            bottom=XLABEL_ROOM,
            top=legend_height(legend_entries, legend_cols) + TITLE_ROOM,
            wspace=0.45,
            hspace=XLABEL_ROOM if len(combos) > 1 else 0.0,
        )
        handles: list[Line2D] = []
        for row, combo in enumerate(combos):
            chosen = frame
            for name, value in zip(panel_axes, combo, strict=True):
                chosen = chosen[chosen[name] == value]
            row_axes = axes[row * cols : (row + 1) * cols]
            for ax, (metric, title) in zip(row_axes, SWEEP_METRICS.items(), strict=False):
                log_axes(ax, x=log_x)
                for method in methods:
                    for k, value in enumerate(steps or [None]):
                        part = chosen[chosen["method"] == method]
                        if value is not None:
                            part = part[part[step] == value]
                        label = method + (f", {_value_text(step, value)}" if steps else "")
                        _drawn(
                            ax,
                            part[x].to_numpy(float),
                            part[metric].abs().to_numpy(float),
                            color=METHOD_COLORS[method],
                            marker=METHOD_MARKERS[method],
                            markersize=2.2,
                            linestyle=STEP_STYLES[k % len(STEP_STYLES)],
                            label=label,
                        )
                if row == 0:
                    title_above(ax, title)
            if ratios:
                ax = row_axes[-1]
                log_axes(ax, x=log_x)
                ax.axhline(1.0, color=GREY, linewidth=0.5, zorder=0)
                pairs = method_ratios(chosen, keys)
                for color, metric in zip(SERIES_COLORS, SWEEP_METRICS, strict=False):
                    for k, value in enumerate(steps or [None]):
                        part = pairs if value is None else pairs[pairs[step] == value]
                        _drawn(
                            ax,
                            part[x].to_numpy(float),
                            part[f"{metric}_ratio"].to_numpy(float),
                            color=color,
                            marker=".",
                            markersize=2.0,
                            linestyle=STEP_STYLES[k % len(STEP_STYLES)],
                            label=f"ratio, {RATIO_LABELS[metric]}" if k == 0 else None,
                        )
                if row == 0:
                    title_above(ax, "conventional / improved")
            if panel_axes:
                row_axes[-1].annotate(
                    ", ".join(_value_text(n, v) for n, v in zip(panel_axes, combo, strict=True)),
                    xy=(1.0, 0.5),
                    xycoords="axes fraction",
                    xytext=(6, 0),
                    textcoords="offset points",
                    rotation=270,
                    ha="left",
                    va="center",
                    fontsize=6.5,
                )
            if row == 0:
                shown = [row_axes[0], *row_axes[len(SWEEP_METRICS) :]]
                handles = [
                    line
                    for ax in shown
                    for line in ax.get_lines()
                    if not str(line.get_label()).startswith("_")
                ]
        for ax in axes[-cols:]:
            ax.set_xlabel(AXIS_LABELS.get(x, x), labelpad=1)
        legend_above(fig, handles, [str(h.get_label()) for h in handles], legend_cols)
        finish(fig)
        if log_x:
            # a log axis of less than a decade or two shows too few powers of ten to read off
            ends = (float(frame[x].min()), float(frame[x].max()))
            for ax in axes:
                tick_ends(ax.xaxis, ends)
    return fig
