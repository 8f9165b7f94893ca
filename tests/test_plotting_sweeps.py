"""The figure of a sweep (plotting.sweeps): a column per error and the ratios, a row per panel."""

import numpy as np
import pandas as pd

from piperobot.plotting.sweeps import SWEEP_METRICS, method_ratios, sweep_figure


def _frame() -> pd.DataFrame:
    # two values of f (the panels), three of omega, two steps, both methods
    rows = []
    for f in (1.0, 2.0):
        for omega in (0.5, 1.0, 2.0):
            for n in (40, 80):
                for method, scale in (("conventional", 4.0), ("improved", 1.0)):
                    error = scale * f * omega / n
                    rows.append(
                        dict(omega=omega, f=f, steps_per_period=n, method=method)
                        | {metric: error for metric in SWEEP_METRICS}
                        | {"drift_per_period_error": -error}
                    )
    return pd.DataFrame(rows)


def test_the_ratio_pairs_the_methods_at_the_same_other_values():
    pairs = method_ratios(_frame(), ["omega", "f", "steps_per_period"])
    assert len(pairs) == 12
    # the drift error is signed; its ratio is of absolute values
    assert np.allclose(pairs["drift_per_period_error_ratio"], 4.0)
    assert np.allclose(pairs["max_abs_x_error_ratio"], 4.0)


def test_a_row_per_panel_a_series_per_method_and_step():
    fig = sweep_figure(_frame(), "omega", ["f"], "steps_per_period", log_x=True)
    axes = fig.axes
    assert len(axes) == 2 * 4  # two values of f, three errors and the ratios
    error_axes = [ax for k, ax in enumerate(axes) if k % 4 != 3]
    for ax in error_axes:
        lines = ax.get_lines()
        assert len(lines) == 4  # two methods x two steps
        assert all(len(line.get_xdata()) == 3 for line in lines)
    ratio = axes[3]
    ratios = [line for line in ratio.get_lines() if len(line.get_xdata()) == 3]
    assert len(ratios) == 3 * 2 and all(np.allclose(line.get_ydata(), 4.0) for line in ratios)
    assert axes[0].get_xscale() == "log"
    labels = [t.get_text() for t in fig.legends[0].get_texts()]
    assert "conventional, $N$ = 40" in labels and "ratio, drift" in labels


def test_one_method_draws_no_ratios_and_no_panels_without_other_axes():
    frame = _frame()
    frame = frame[(frame["method"] == "improved") & (frame["f"] == 1.0)]
    fig = sweep_figure(frame, "omega", [], "steps_per_period", log_x=False)
    assert len(fig.axes) == len(SWEEP_METRICS)
    assert fig.axes[0].get_xscale() == "linear"
