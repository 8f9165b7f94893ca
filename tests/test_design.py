"""The design map: chunks, rows against single-case runs, config validation, the command."""

import math
import os
import pty
import subprocess
import sys

import numpy as np
import pandas as pd
import pytest
from pydantic import ValidationError

from piperobot.config import Case, DesignStudy, ModelParams, PipelineConfig
from piperobot.io import read_table
from piperobot.numerics.interpolation import hermite_displacement
from piperobot.numerics.methods import simulate
from piperobot.numerics.model import quasi_static_velocity
from piperobot.studies.design import (
    DESIGN_COLUMNS,
    chunk_points,
    design_macros,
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


def test_quasi_static_limit_uses_the_size_of_the_force():
    assert quasi_static_velocity(1.0, 1.0, 0.1) == pytest.approx((5 - 0.5) / math.pi)
    assert quasi_static_velocity(-1.0, 1.0, 0.1) == quasi_static_velocity(1.0, 1.0, 0.1)
    assert quasi_static_velocity(1.0, 1.0, 0.0) == math.inf


def test_largest_errors_and_macros_say_where(small_table):
    largest = largest_errors(small_table)
    assert len(largest) == 4
    for row in largest.itertuples():
        part = small_table[
            (small_table.method == row.method)
            & (small_table.steps_per_period == row.steps_per_period)
        ]
        assert abs(row.drift_rel_error) == part.drift_rel_error.abs().max()
    values = design_macros(small_table, SMALL)
    assert values["design", "points"] == "15"
    assert "conventional:" in values["design", "largest"]
    assert r"\omega = " in values["design", "improved_n80_where"]


@pytest.mark.parametrize(
    "values, path",
    [
        ({"h_ratio": [1.0]}, "h_ratio.0"),
        ({"h_ratio": [-0.1]}, "h_ratio.0"),
        ({"omega": {"start": 2.0, "stop": 1.0}}, "omega"),
        ({"omega": {"num": 0}}, "omega.num"),
        ({"periods": 0}, "periods"),
        ({"periods": 100000, "steps_per_period": [80]}, ""),
        ({"chunk_size": 0}, "chunk_size"),
        ({"h_ratio": []}, ""),
        ({"steps_per_period": [True]}, "steps_per_period.0"),
    ],
)
def test_bad_design_sections_are_refused_with_their_path(values, path):
    with pytest.raises(ValidationError) as info:
        DesignStudy.model_validate(values)
    locations = [".".join(map(str, e["loc"])) for e in info.value.errors()]
    assert any(loc.startswith(path) for loc in locations), locations


def test_the_default_config_holds_the_specs_design_study():
    study = PipelineConfig().studies.design
    assert (study.omega.start, study.omega.stop, study.omega.num) == (0.1, 5.0, 60)
    assert study.h_ratio == [0.05, 0.1, 0.2, 0.5]
    assert (study.steps_per_period, study.periods) == ([40, 80], 100)
    assert study.n_points == 240 and study.n_chunks == 1
    big = DesignStudy(omega={"num": 25_000}, chunk_size=2_500)
    assert big.n_points == 100_000 and big.n_chunks == 40  # tens of jobs, not 10^5


def _design_cli(tmp_path, *args, **kwargs):
    out = tmp_path / "design.parquet"
    command = [sys.executable, "-m", "piperobot.cli", "design", *args, "--out", str(out)]
    return out, subprocess.run(command, capture_output=True, text=True, timeout=300, **kwargs)


def test_design_command_writes_the_pipelines_table(tmp_path, small_table):
    out, result = _design_cli(
        tmp_path,
        "--omega-start",
        "0.3",
        "--omega-stop",
        "4",
        "--omega-num",
        "5",
        "--h-ratio",
        "0",
        "0.1",
        "0.5",
        "--periods",
        "12",
    )
    assert result.returncode == 0, result.stderr
    assert result.stderr == ""  # no progress bar on a pipe
    pd.testing.assert_frame_equal(read_table(out), small_table, check_exact=True)


def test_design_command_refuses_bad_options_in_one_line(tmp_path):
    out, result = _design_cli(tmp_path, "--h-ratio", "1.0")
    assert result.returncode == 2 and "--h-ratio" in result.stderr
    assert len(result.stderr.strip().splitlines()) == 1 and not out.exists()
    _, result = _design_cli(tmp_path, "--periods", "100000", "--steps-per-period", "80")
    assert result.returncode == 2 and "limit of 2000000" in result.stderr


def test_design_command_shows_progress_on_a_terminal(tmp_path):
    leader, follower = pty.openpty()
    out = tmp_path / "design.parquet"
    child = subprocess.Popen(
        [sys.executable, "-m", "piperobot.cli", "design", "--omega-num", "500", "--out", str(out)],
        stdout=subprocess.DEVNULL,
        stderr=follower,
        stdin=subprocess.DEVNULL,
    )
    os.close(follower)
    seen = b""
    while True:
        try:
            chunk = os.read(leader, 4096)
        except OSError:
            break
        if not chunk:
            break
        seen += chunk
    assert child.wait(timeout=300) == 0
    os.close(leader)
    text = seen.decode()
    assert "design [" in text and "2000/2000 points" in text and text.endswith("\n")
