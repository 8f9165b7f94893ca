"""What every pipeline job does around its work (jobs)."""

import json
import shutil
import subprocess
import sys

import pytest
from clirun import run_cli

from piperobot.config import Case
from piperobot.jobs import InputError, job_log, read_input_metrics, read_input_samples
from piperobot.metrics import PARAMETER_COLUMNS, compute_metrics, metrics_json
from piperobot.numerics.methods import simulate

TINY_PAPER = r"""\documentclass{article}
\begin{document}
A page.
\end{document}
"""


def test_a_log_that_cannot_be_opened_is_one_line(tmp_path):
    (tmp_path / "file").write_text("")
    code = (
        "from piperobot.jobs import job_log\n"
        f"with job_log({str(tmp_path / 'file' / 'job.log')!r}, 'simulate_case n40'):\n"
        "    pass\n"
    )
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert result.returncode == 1
    (line,) = result.stderr.strip().splitlines()
    assert line.startswith("simulate_case n40 failed: cannot write its log")


def test_a_failing_block_logs_its_traceback_and_prints_one_line(tmp_path, capsys):
    log = tmp_path / "logs" / "job.log"
    with pytest.raises(SystemExit) as stop, job_log(log, "make_tables"):
        raise ValueError("a metrics file is wrong")
    assert stop.value.code == 1
    (line,) = capsys.readouterr().err.strip().splitlines()
    assert line == f"make_tables failed: a metrics file is wrong (traceback in {log})"
    assert "Traceback" in log.read_text() and "ValueError" in log.read_text()


# --- wrong data never reaches the tables (issue: a swapped or edited input) -----------
# tests/test_faults.py runs one of each through the pipeline's jobs


def _rewrite(path, change):
    """Rewrite a Parquet file with plain pyarrow, as another tool would (no page checksums)."""
    import pyarrow.parquet as pq

    table = pq.read_table(path)
    pq.write_table(change(table), path)


def _scaled(table):
    import pyarrow as pa
    import pyarrow.compute as pc

    x = table.column("x")
    return table.set_column(table.schema.get_field_index("x"), "x", pc.multiply(x, pa.scalar(1.5)))


def _doubled(table):
    import pyarrow as pa

    return pa.concat_tables([table, table])


def _without_metadata(table):
    return table.replace_schema_metadata(None)


def _simulated(path, steps):
    args = ["--steps-per-period", str(steps), "--method", "improved", "--out", str(path)]
    ran = run_cli("simulate", *args)
    assert ran.returncode == 0, ran.stderr


def test_swapped_foreign_or_rewritten_samples_are_refused_with_the_advice(tmp_path):
    target, other = tmp_path / "n40-improved.parquet", tmp_path / "n80-improved.parquet"
    _simulated(other, 80)
    expected = Case(steps_per_period=40, method="improved")
    faults = {
        "another case": lambda: shutil.copy(other, target),
        "the exact solution": lambda: run_cli("exact", "--out", str(target)),
        "values scaled": lambda: _rewrite(target, _scaled),
        "rows doubled": lambda: _rewrite(target, _doubled),
        "no metadata": lambda: _rewrite(target, _without_metadata),
    }
    for name, damage in faults.items():
        _simulated(target, 40)
        read_input_samples(target, expected)  # the good file is read
        damage()
        with pytest.raises(InputError) as refused:
            read_input_samples(target, expected)
        message = str(refused.value)
        assert f"{target} cannot be used" in message, name
        assert "delete it and run again" in message and "\n" not in message, name


METRICS_EDITS = {
    "a metric deleted": (lambda d: d.pop("v_end"), "v_end: Field required"),
    "an unknown key": (lambda d: d.update(bogus=1), "bogus: unknown key"),
    "a negative size": (lambda d: d.update(max_abs_x_error=-3), "max_abs_x_error"),
    "a count made null": (lambda d: d.update(n_crossings=None), "n_crossings"),
    "a bool for a count": (lambda d: d.update(n_steps=True), "n_steps"),
}


def test_hand_edited_or_broken_metrics_files_are_refused_naming_the_file(tmp_path):
    samples, path = tmp_path / "n40-improved.parquet", tmp_path / "n40-improved.json"
    _simulated(samples, 40)
    good = run_cli("metrics", str(samples)).stdout
    path.write_text(good)
    assert read_input_metrics(path) == json.loads(good)
    for name, (edit, expected) in METRICS_EDITS.items():
        values = json.loads(good)
        edit(values)
        path.write_text(json.dumps(values))
        with pytest.raises(InputError) as refused:
            read_input_metrics(path)
        assert str(path) in str(refused.value) and expected in str(refused.value), name
    for text in ("{\n\n", "[1, 2]", '{"n_steps": 1, "n_steps": 2}'):
        path.write_text(text)
        with pytest.raises(InputError) as refused:
            read_input_metrics(path)
        assert str(path) in str(refused.value) and "\n" not in str(refused.value), text


def test_a_metrics_file_says_what_it_scored_and_is_refused_for_another_case(tmp_path):
    case = Case(steps_per_period=40, method="improved", periods=2)
    metrics = compute_metrics(simulate(case), case)
    text = metrics_json(metrics, case)
    written = json.loads(text)
    # the parameters first, then the metrics
    assert list(written)[: len(PARAMETER_COLUMNS)] == list(PARAMETER_COLUMNS)
    assert written["steps_per_period"] == 40 and written["method"] == "improved"
    path = tmp_path / "n40-improved.json"
    path.write_text(text)
    assert read_input_metrics(path, case) == read_input_metrics(path)
    assert set(read_input_metrics(path, case)) == set(metrics)
    other = Case(steps_per_period=80, method="improved", periods=2)
    with pytest.raises(InputError) as refused:
        read_input_metrics(path, other)
    said = str(refused.value)
    # the first parameter that differs: T, 2 pi / 40 against 2 pi / 80
    assert f"it was computed for another case: T {case.time_step!r} (this case: " in said
    assert str(path) in said
    # a file written before the metrics carried the parameters is still read
    path.write_text(metrics_json(metrics))
    assert read_input_metrics(path, other) == read_input_metrics(path)
