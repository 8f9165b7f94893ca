"""Comparing a metrics table with a baseline (baseline, compare-metrics)."""

import math

import pytest

from piperobot.baseline import TableError, compare_metrics, read_metrics_table
from piperobot.cli import main
from piperobot.config import ConvergenceStudy, ModelParams, PipelineConfig
from piperobot.metrics import compute_metrics, metrics_frame
from piperobot.numerics.methods import simulate
from piperobot.studies.convergence import convergence_errors, observed_orders


@pytest.fixture(scope="module")
def paper_metrics():
    cases = PipelineConfig().case_list()
    rows = {i: compute_metrics(simulate(c), c) for i, c in cases.items()}
    return cases, metrics_frame(rows)


@pytest.fixture(scope="module")
def convergence():
    study = ConvergenceStudy()
    errors = convergence_errors(study, ModelParams())
    return errors, observed_orders(errors, study.fit_from)


def _write(frame, path):
    frame.to_csv(path, index=False)
    return str(path)


def test_compare_metrics_flags_a_perturbed_value(tmp_path, paper_metrics, capsys):
    _, metrics = paper_metrics
    baseline = _write(metrics, tmp_path / "baseline.csv")
    assert main(["compare-metrics", baseline, baseline]) == 0
    perturbed = metrics.copy()
    perturbed.loc[1, "force_error_origin"] *= 1 + 1e-6
    new = _write(perturbed, tmp_path / "new.csv")
    capsys.readouterr()
    assert main(["compare-metrics", new, baseline]) == 1
    out = capsys.readouterr().out
    assert "1 values moved" in out
    assert "n40-improved force_error_origin" in " ".join(out.split())
    # a looser tolerance lets it pass
    assert main(["compare-metrics", new, baseline, "--rtol", "1e-5"]) == 0


def test_compare_metrics_reports_missing_cases(tmp_path, paper_metrics, capsys):
    _, metrics = paper_metrics
    baseline = _write(metrics, tmp_path / "baseline.csv")
    shorter = _write(metrics.iloc[:3], tmp_path / "shorter.csv")
    capsys.readouterr()
    assert main(["compare-metrics", shorter, baseline]) == 1
    assert "n80-improved" in capsys.readouterr().out


def test_compare_metrics_treats_nan_as_equal_to_nan(tmp_path, paper_metrics):
    _, metrics = paper_metrics
    with_nan = metrics.assign(crossing_time_error=math.nan)
    path = _write(with_nan, tmp_path / "nan.csv")
    assert main(["compare-metrics", path, path]) == 0


def test_compare_metrics_compares_metrics_only_and_reads_a_baseline_without_parameters(
    tmp_path, paper_metrics, convergence, capsys
):
    cases, metrics = paper_metrics
    rows = metrics.set_index("case").to_dict(orient="index")
    with_parameters = _write(metrics_frame(rows, cases), tmp_path / "new.csv")
    without = _write(metrics, tmp_path / "baseline.csv")
    capsys.readouterr()
    assert main(["compare-metrics", with_parameters, without]) == 0
    said = capsys.readouterr().out
    assert "not the case's parameters (" in said and "omega" in said and "method" in said
    # a parameter that differs is not a metric that moved; a metric is
    errors, _ = convergence
    path = _write(errors, tmp_path / "errors.csv")
    other = _write(errors.assign(method=errors.method.str.upper()), tmp_path / "other.csv")
    assert main(["compare-metrics", other, path]) == 0
    moved = _write(errors.assign(x_end=errors.x_end * (1 + 1e-6)), tmp_path / "moved.csv")
    capsys.readouterr()
    assert main(["compare-metrics", moved, path]) == 1
    assert "x_end " in capsys.readouterr().out


def _table(tmp_path, name, text):
    path = tmp_path / name
    path.write_text(text)
    return read_metrics_table(path)


@pytest.mark.parametrize(
    "old, new, moved",
    [
        ("inf", "inf", False),
        ("-inf", "-inf", False),
        ("nan", "nan", False),
        ("", "", False),
        ("inf", "0", True),
        ("inf", "-inf", True),
        ("inf", "nan", True),
        ("1.0", "inf", True),
        ("nan", "1.0", True),
        ("", "1.0", True),
        ("1.0", "1.0000000001", False),
        ("1.0", "1.01", True),
    ],
)
def test_non_finite_values_move_unless_equal(tmp_path, old, new, moved):
    baseline = _table(tmp_path, "old.csv", f"case,x_end\nn40,{old}\n")
    current = _table(tmp_path, "new.csv", f"case,x_end\nn40,{new}\n")
    assert len(compare_metrics(current, baseline)) == int(moved)


def test_case_ids_stay_text(tmp_path):
    ids = ["007", "7", "True", "true", "1e5", "100000", "NA", "null", "nan"]
    text = "case,x_end\n" + "".join(f"{i},{k}.0\n" for k, i in enumerate(ids))
    table = _table(tmp_path, "ids.csv", text)
    assert list(table) == ids
    assert compare_metrics(table, table).empty
    assert len(compare_metrics(table, _table(tmp_path, "one.csv", "case,x_end\n7,1.0\n"))) == 8


@pytest.mark.parametrize(
    "text, expected",
    [
        ("case,x_end,x_end\nn40,1,1\n", "column 'x_end' appears more than once"),
        ("case,x_end\nn40,1\nn40,2\n", "case 'n40' appears more than once"),
        ("case,x_end\nn40,1,2\n", "line 2 has 3 fields"),
        ("case,x_end\nn40,True\n", "x_end of case 'n40' is not a number"),
        ("x_end\n1\n", "no 'case' column"),
    ],
)
def test_tables_that_cannot_be_compared_are_refused(tmp_path, text, expected):
    with pytest.raises(TableError, match=expected):
        _table(tmp_path, "bad.csv", text)
