"""The study figures (plotting.studies): one series per line, the panels the captions name."""

import math

import matplotlib as mpl
import numpy as np
import pandas as pd
import pytest
from matplotlib.backends.backend_agg import FigureCanvasAgg

from piperobot.casedata import residuals, time_errors
from piperobot.config import PAPER_STEPS, PipelineConfig
from piperobot.numerics.methods import simulate
from piperobot.plotting.studies import (
    SENSITIVITY_TITLES,
    design_error_figure,
    design_velocity_figure,
    residuals_figure,
    sawtooth_figure,
    sensitivity_figure,
    time_errors_figure,
    workprecision_figure,
)
from piperobot.plotting.style import METHOD_COLORS, SOLVER_COLORS, STYLE, save_figure
from piperobot.studies.sensitivity import RATIO_METRICS


def _ratios() -> pd.DataFrame:
    steps = np.array([30.0, 40.0, 55.5, 80.0, 120.25, 160.0])
    frame = pd.DataFrame(
        {"T": 2 * math.pi / steps, "steps_per_period": steps, "commensurate": steps % 1 == 0}
    )
    for metric in RATIO_METRICS:
        frame[f"{metric}_ratio"] = np.linspace(2.0, 300.0, len(steps))
    return frame


def test_sensitivity_figure_has_a_panel_per_ratio_and_marks_the_papers_steps(tmp_path):
    fig = sensitivity_figure(_ratios(), PAPER_STEPS)
    panels = [ax for ax in fig.axes if ax.axison]
    assert len(panels) == len(SENSITIVITY_TITLES) == len(RATIO_METRICS)
    for ax in panels:
        points = [line for line in ax.lines if line.get_linestyle() == "None"]
        assert [len(line.get_xdata()) for line in points] == [4, 2]  # integer, non-integer
        marked = sorted(line.get_xdata()[0] for line in ax.lines if line.get_linestyle() == "--")
        assert marked == pytest.approx(sorted(2 * math.pi / n for n in PAPER_STEPS))
        assert ax.get_xscale() == ax.get_yscale() == "log"
    save_figure(fig, tmp_path / "s.pdf", tmp_path / "s.png")


def _cost() -> pd.DataFrame:
    rows = []
    for label, integrator, method, events in (
        ("conventional Newmark", "newmark", "conventional", False),
        ("improved Newmark", "newmark", "improved", False),
        ("improved Newmark, batch of 10", "newmark-batch", "improved", False),
        ("RK45, events", "solve_ivp", "RK45", True),
        ("RK45, no events", "solve_ivp", "RK45", False),
    ):
        for k in range(3):
            rows.append(
                {
                    "label": label,
                    "integrator": integrator,
                    "method": method,
                    "events": events,
                    "rhs_calls": 100 * (k + 1),
                    "max_abs_x_error": 10.0 ** -(k + 1),
                    "drift_rel_error": -(10.0 ** -(k + 2)),
                }
            )
    return pd.DataFrame(rows)


def test_workprecision_figure_draws_every_series_in_both_panels():
    fig = workprecision_figure(_cost(), "rhs_calls", "calls")
    assert len(fig.axes) == 2
    for ax in fig.axes:
        assert len(ax.lines) == 5
        assert ax.get_xscale() == ax.get_yscale() == "log"
        colours = [line.get_color() for line in ax.lines]
        assert colours[:2] == [METHOD_COLORS["conventional"], METHOD_COLORS["improved"]]
        assert colours[3] == colours[4] == SOLVER_COLORS["RK45"]
        # dashed without events, solid with
        assert [line.get_linestyle() for line in ax.lines[3:]] == ["-", "--"]
        # the size of a negative drift error is drawn
        assert all((line.get_ydata() > 0).all() for line in ax.lines)
    assert len(fig.legends[0].get_texts()) == 5


def _table(forcings=("constant", "unbalance")) -> pd.DataFrame:
    rows = []
    for forcing in forcings:
        for omega in (0.5, 1.0, 2.0):
            for ratio in (0.1, 0.5):
                for method in ("conventional", "improved"):
                    scale = omega**2 if forcing == "unbalance" else 1.0
                    rows.append(
                        {
                            "omega": omega,
                            "h_ratio": ratio,
                            "h1": 1.0,
                            "h2": ratio,
                            "f": scale,
                            "forcing": forcing,
                            "steps_per_period": 40,
                            "method": method,
                            "drift_rel_error": -0.01 * omega,
                            "mean_velocity_exact": scale / omega,
                        }
                    )
    return pd.DataFrame(rows)


def test_design_velocity_figure_has_a_panel_per_forcing_and_limits_only_at_constant_f():
    fig = design_velocity_figure(_table())
    constant, unbalance = fig.axes
    # a curve per friction ratio, plus a dashed quasi-static limit each at constant f
    assert len(unbalance.lines) == 2
    assert len(constant.lines) == 4
    assert [line.get_linestyle() for line in constant.lines].count("--") == 2


def test_a_quasi_static_limit_far_above_the_curves_is_written_not_drawn():
    table = _table()
    table.loc[table["h_ratio"] == 0.1, "h2"] = 0.01  # limit (1/pi)(50 - 0.5) = 15.8
    constant = design_velocity_figure(table).axes[0]
    assert [line.get_linestyle() for line in constant.lines].count("--") == 1
    limits = [t.get_text() for t in constant.texts if t.get_text().startswith("limit")]
    assert len(limits) == 1 and limits[0].startswith("limit 15.8")
    # the curves, 0.5 to 2, keep the panel
    assert constant.get_ylim()[1] < 4


def _data_lines(ax):
    return [line for line in ax.lines if len(line.get_xdata()) > 2]


def test_design_error_figure_draws_the_constant_forcing_only():
    fig = design_error_figure(_table())
    shown = [ax for ax in fig.axes if ax.get_visible()]
    assert len(shown) == 2  # one panel per friction ratio
    for ax in shown:
        lines = _data_lines(ax)
        assert len(lines) == 2 and all(len(line.get_xdata()) == 3 for line in lines)
    only_unbalance = design_error_figure(_table(("unbalance",)))
    assert len([ax for ax in only_unbalance.axes if ax.get_visible()]) == 2


def test_design_error_figure_keeps_the_sign_follows_the_spacing_and_ticks_the_ends():
    table = _table()
    ax = design_error_figure(table, "linear").axes[0]
    # the error is -0.01 omega: drawn negative, in per cent, on a symmetric-log axis
    np.testing.assert_allclose(_data_lines(ax)[0].get_ydata(), -1.0 * np.array([0.5, 1.0, 2.0]))
    assert ax.get_yscale() == "symlog" and ax.get_xscale() == "linear"
    assert design_error_figure(table).axes[0].get_xscale() == "log"
    ticks = ax.xaxis.get_majorticklocs()
    assert ticks.min() == table["omega"].min() and ticks.max() == table["omega"].max()


def test_three_ratios_put_the_legend_in_the_fourth_panel():
    table = pd.concat([_table(), _table().assign(h_ratio=0.7)], ignore_index=True)
    fig = design_error_figure(table)
    shown = [ax for ax in fig.axes if ax.get_visible()]
    assert len(shown) == 4 and not fig.legends
    assert shown[3].get_legend() is not None and not shown[3].axison


def test_sawtooth_figure_has_two_rows_per_step_size():
    offsets = pd.DataFrame(
        {
            "omega": [1.0, 2.0, 1.0, 2.0],
            "h_ratio": 0.1,
            "steps_per_period": [40, 40, 80, 80],
            "offset_backward": [0.9, 0.1, 0.8, 0.2],
            "offset_forward": [0.3, 0.4, 0.6, 0.8],
            "conventional_error": [-0.02, -0.01, -0.005, -0.002],
            "improved_error": [-0.003, -0.002, -0.001, -0.0005],
        }
    )
    fig = sawtooth_figure(offsets)
    assert len(fig.axes) == 4
    top, bottom = fig.axes[0], fig.axes[1]
    np.testing.assert_allclose(top.lines[0].get_ydata(), [-2.0, -1.0])  # per cent
    assert bottom.get_ylim() == (0.0, 1.0)
    assert len(fig.legends[0].get_texts()) == 4


def _labels(fig, axis_of):
    """The tick labels each axis shows once drawn (inside its view), by axes."""
    with mpl.rc_context(STYLE):
        FigureCanvasAgg(fig).draw()
    shown = []
    for ax in fig.axes:
        axis = axis_of(ax)
        lo, hi = sorted(axis.get_view_interval())
        ticks = zip(axis.get_majorticklocs(), axis.get_ticklabels(), strict=False)
        shown.append([t.get_text() for v, t in ticks if lo <= v <= hi])
    return shown


def test_omega_axes_are_labelled_at_1_2_and_5_with_minor_ticks():
    rows = _table()
    omegas = np.geomspace(0.1, 5.0, 25)
    table = pd.concat(
        [rows[rows["omega"] == 1.0].assign(omega=w, mean_velocity_exact=1 / w) for w in omegas]
    )
    for fig in (design_velocity_figure(table), design_error_figure(table)):
        shown = [ax for ax in fig.axes if ax.get_visible()]
        for labels in _labels(fig, lambda ax: ax.xaxis)[: len(shown)]:
            assert labels == ["0.1", "0.2", "0.5", "1", "2", "5"]
        for ax in shown:  # drawn as marks by plotting.style.finish
            marks = [a for a in ax.get_children() if a.get_gid() == "minor x ticks"]
            assert marks and all(len(line.get_xdata()) > 0 for line in marks[0].lines)


def test_residual_figure_colours_the_method_and_marks_the_step_size():
    cases = PipelineConfig().case_list()
    fig = residuals_figure(residuals({i: (simulate(c), c) for i, c in cases.items()}))
    assert len(fig.axes) == 2  # a panel per method, so that no method hides the other
    for ax, method in zip(fig.axes, ("conventional", "improved"), strict=True):
        assert method in [t.get_text() for t in ax.texts]
        series = [line for line in ax.lines if not line.get_label().startswith("_")]
        assert [line.get_label() for line in series] == [
            f"{method}, $N = 40$",
            f"{method}, $N = 80$",
        ]
        assert all(line.get_color() == METHOD_COLORS[method] for line in series)
        # N = 40 a ring, N = 80 a smaller dot: at one place both stay visible
        ring, dot = series
        assert ring.get_markerfacecolor() == "none" and dot.get_markerfacecolor() != "none"
        assert dot.get_markersize() < 0.6 * ring.get_markersize()


def test_small_velocity_errors_are_labelled_in_units_of_a_power_of_ten():
    cases = PipelineConfig().case_list()
    fig = time_errors_figure(
        time_errors([(simulate(c), c) for i, c in cases.items() if "n80" in i])
    )
    x_axes, v_axes = fig.axes
    assert v_axes.get_ylabel().endswith(r"($\times 10^{-3}$)")
    assert "times" not in x_axes.get_ylabel()  # -0.07 at most: plain numbers
    x_labels, v_labels = _labels(fig, lambda ax: ax.yaxis)
    assert v_labels == ["\N{MINUS SIGN}6", "\N{MINUS SIGN}4", "\N{MINUS SIGN}2", "0"]
    assert all(ax.yaxis.get_offset_text().get_text() == "" for ax in fig.axes)
