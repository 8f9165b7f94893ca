"""The design map (studies.design): chunks, rows against single-case runs, largest errors."""

import math

import numpy as np
import pandas as pd
import pytest

from piperobot.config import Case, DesignStudy, ModelParams
from piperobot.numerics.interpolation import hermite_displacement
from piperobot.numerics.methods import simulate
from piperobot.numerics.model import quasi_static_velocity
from piperobot.studies.design import (
    DESIGN_COLUMNS,
    chunk_points,
    design_points,
    design_table,
    largest_errors,
    point_model,
)

SMALL = DesignStudy(
    omega={"start": 0.3, "stop": 4.0, "num": 5},
    h_ratio=[0.0, 0.1, 0.5],
    periods=12,
    chunk_size=4,
)


@pytest.fixture(scope="module")
def small_table():
    return design_table(SMALL, ModelParams(), design_points(SMALL))


def test_table_has_the_spec_columns_one_row_per_point_step_and_method(small_table):
    assert tuple(small_table.columns) == DESIGN_COLUMNS
    assert len(small_table) == 5 * 3 * 2 * 2
    assert small_table.method.tolist()[:4] == ["conventional", "improved"] * 2
    assert np.allclose(small_table.h2, small_table.h_ratio * small_table.h1)
    expected = small_table.drift_steady_exact * small_table.omega / (2 * math.pi)
    assert np.array_equal(small_table.mean_velocity_exact, expected)


def test_chunks_give_the_same_table_as_one_job(small_table):
    chunks = [design_table(SMALL, ModelParams(), chunk_points(SMALL, k)) for k in range(4)]
    assert SMALL.n_chunks == 4 and [len(c) for c in chunks] == [16, 16, 16, 12]
    joined = pd.concat(chunks, ignore_index=True)
    pd.testing.assert_frame_equal(joined, small_table, check_exact=True)


def test_a_row_equals_its_single_case_run(small_table):
    for i in (0, 7, 25, 58):
        row = small_table.iloc[i]
        model = point_model(ModelParams(), row.omega, row.h_ratio)
        case = Case(
            model=model,
            steps_per_period=int(row.steps_per_period),
            method=row.method,
            periods=SMALL.periods,
        )
        samples = simulate(case)
        t, x, v = (samples[c].to_numpy() for c in ("t", "x", "v"))
        drift = x[-1] - hermite_displacement(t, x, v, case.t_end - model.period)
        # the batch does the single loop's arithmetic; allow the last bits of np.sin
        assert row.drift == pytest.approx(drift, rel=1e-12, abs=1e-14)
        assert row.drift_rel_error == pytest.approx(
            (row.drift - row.drift_exact) / row.drift_exact, rel=1e-12
        )


def test_the_mean_velocity_falls_with_omega_and_nears_the_quasi_static_limit():
    study = DesignStudy(
        omega={"start": 0.02, "stop": 5.0, "num": 12},
        h_ratio=[0.2, 0.5],
        steps_per_period=[40],
        method=["improved"],
        periods=3,
    )
    table = design_table(study, ModelParams(), design_points(study))
    for ratio, group in table.groupby("h_ratio"):
        velocity = group.sort_values("omega").mean_velocity_exact.to_numpy()
        assert np.all(np.diff(velocity) < 0)  # no best frequency in this model
        limit = quasi_static_velocity(1.0, 1.0, ratio)
        # second order in omega / 2 h2 (tests/test_batch.py); at 0.02 within 1 %
        assert velocity[0] == pytest.approx(limit, rel=0.01)


def test_largest_errors_and_macros_say_where(small_table):
    largest = largest_errors(small_table)
    assert len(largest) == 4
    for row in largest.itertuples():
        part = small_table[
            (small_table.method == row.method)
            & (small_table.steps_per_period == row.steps_per_period)
        ]
        assert abs(row.drift_rel_error) == part.drift_rel_error.abs().max()


def test_a_map_without_force_has_undefined_errors_not_a_crash():
    # f = 0: no drift, so no relative error; the largest error is undefined, not a failure
    study = DesignStudy(omega={"num": 3}, h_ratio=[0.1, 0.5], periods=5)
    table = design_table(study, ModelParams(f=0.0), design_points(study))
    assert table["drift_exact"].eq(0.0).all() and table["drift_rel_error"].isna().all()
    largest = largest_errors(table)
    assert len(largest) == 4 and largest["drift_rel_error"].isna().all()
    assert list(largest.columns) == [
        "method",
        "steps_per_period",
        "drift_rel_error",
        "omega",
        "h_ratio",
    ]
