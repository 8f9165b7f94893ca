"""The LaTeX of the studies (latex.studies): tables, numbers, figure floats."""

import pytest

from piperobot.config import ConvergenceStudy, ModelParams
from piperobot.latex.studies import orders_table_tex
from piperobot.studies.convergence import convergence_errors, observed_orders


@pytest.fixture(scope="module")
def convergence():
    study = ConvergenceStudy()
    errors = convergence_errors(study, ModelParams())
    return errors, observed_orders(errors, study.fit_from)


def test_orders_table_says_about_two_for_improved_displacement(convergence):
    _, orders = convergence
    text = orders_table_tex(orders)
    row = next(line for line in text.splitlines() if line.startswith("largest displacement"))
    cells = row.removesuffix(r" \\").split("&")[1:]
    conventional, improved = (float(cell) for cell in cells)
    assert abs(improved - 2.0) < 0.1
    assert 1.8 < conventional < 2.4  # about 2 by least squares, with irregular ratios
