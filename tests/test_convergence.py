"""The convergence study (studies.convergence): errors over the ladder and their orders."""

import numpy as np
import pytest

from piperobot.config import ConvergenceStudy, ModelParams
from piperobot.studies.convergence import convergence_errors, observed_orders


@pytest.fixture(scope="module")
def convergence():
    study = ConvergenceStudy()
    errors = convergence_errors(study, ModelParams())
    return errors, observed_orders(errors, study.fit_from)


def test_improved_force_residual_falls_as_t_squared_conventional_as_t(convergence):
    errors, orders = convergence
    order = orders.set_index(["method", "metric"])["order"]
    assert 1.8 < order["improved", "force_error_origin"] < 2.2
    assert 0.7 < order["conventional", "force_error_origin"] < 1.3
    # the conventional residual stalls from one halving to the next: it moves in steps
    conventional = errors[errors.method == "conventional"].sort_values("T")
    ratios = conventional.force_error_origin.to_numpy()[1:] / conventional.force_error_origin[:-1]
    assert np.min(np.abs(ratios.to_numpy() - 1.0)) < 0.01


def test_each_order_has_scipys_95_per_cent_interval(convergence):
    from scipy.stats import linregress, t

    errors, orders = convergence
    fitted = errors[errors["steps_per_period"] >= ConvergenceStudy().fit_from]
    for row in orders.itertuples():
        group = fitted[fitted["method"] == row.method]
        fit = linregress(np.log(group["T"]), np.log(np.abs(group[row.metric])))
        half = t.ppf(0.975, len(group) - 2) * fit.stderr
        assert row.order == pytest.approx(fit.slope, rel=1e-10)
        assert (row.order_low, row.order_high) == pytest.approx(
            (fit.slope - half, fit.slope + half), rel=1e-9
        )
    # the irregular conventional residual has the wide interval the issue measured
    conventional = orders.set_index(["method", "metric"]).loc["conventional", "force_error_origin"]
    assert 0.3 < (conventional.order_high - conventional.order_low) / 2 < 0.5
