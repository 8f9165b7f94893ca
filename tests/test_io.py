"""Parquet files of samples and tables (io): round trips and what the reader refuses."""

import json
import os

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq
import pytest

from piperobot.atomic import write_output
from piperobot.config import Case, ExactRun
from piperobot.environment import environment_id, lock_differences
from piperobot.io import (
    _KIND,
    SCHEMA,
    ParquetError,
    _parquet_writer,
    content_digest,
    library_versions,
    read_samples,
    write_samples,
)
from piperobot.numerics.exact import exact_columns, exact_samples, solve_exact
from piperobot.numerics.methods import simulate, simulate_columns

CASE = Case(steps_per_period=40, method="improved")


def stored_metadata(path):
    """The piperobot key-value metadata of a file, as pyarrow reads it."""
    raw = pq.read_schema(path).metadata
    return {k.decode(): v.decode() for k, v in raw.items() if k.startswith(b"piperobot.")}


@pytest.fixture(scope="module")
def samples():
    return simulate(CASE)


def test_round_trip_keeps_values_and_metadata(tmp_path):
    case = Case(steps_per_period=40, method="improved", model={"f": -0.7, "v0": 0.3})
    samples = simulate(case)
    path = tmp_path / "case.parquet"
    write_samples(samples, case, path)
    back, run = read_samples(path)
    assert run == case
    assert back.equals(samples)
    assert list(back.columns) == list(samples.columns)
    metadata = stored_metadata(path)
    assert metadata["piperobot.kind"] == "simulation"
    assert json.loads(metadata["piperobot.versions"]) == library_versions()


def test_exact_run_round_trip(tmp_path):
    run = ExactRun(periods=3, points_per_period=20)
    samples = exact_samples(solve_exact(run.model, run.t_end), run.points_per_period)
    write_samples(samples, run, tmp_path / "exact.parquet")
    back, back_run = read_samples(tmp_path / "exact.parquet")
    assert back_run == run
    assert back.equals(samples)


def test_same_input_gives_same_bytes(tmp_path):
    case = Case(steps_per_period=80, method="conventional")
    write_samples(simulate(case), case, tmp_path / "a.parquet")
    write_samples(simulate(case), case, tmp_path / "b.parquet")
    assert (tmp_path / "a.parquet").read_bytes() == (tmp_path / "b.parquet").read_bytes()


@pytest.mark.parametrize(
    "run",
    [
        Case(steps_per_period=39, method="improved", model={"v0": 0.3}, periods=13),
        Case(steps_per_period=40, method="conventional"),
        ExactRun(periods=3, points_per_period=21),
    ],
    ids=["improved", "conventional", "exact"],
)
def test_columns_frames_and_pyarrows_own_conversion_give_the_same_file(tmp_path, run):
    # the writer builds Arrow columns from the arrays' buffers (pa.array would
    # import pandas): a flag packed in the wrong bit, or a column read with the
    # wrong stride, would make another file than pyarrow's conversion of the frame
    if isinstance(run, Case):
        columns, frame = simulate_columns(run), simulate(run)
    else:
        solution = solve_exact(run.model, run.t_end)
        columns = exact_columns(solution, run.points_per_period)
        frame = exact_samples(solution, run.points_per_period)
    assert len(frame) % 8  # a partial last byte of flags
    assert frame["crossing"].any() == (getattr(run, "method", "") != "conventional")
    write_samples(columns, run, tmp_path / "columns.parquet")
    write_samples(frame, run, tmp_path / "frame.parquet")
    # a frame of every other row: its columns are strided views
    strided = pd.DataFrame({name: frame[name].to_numpy()[::2] for name in frame}, copy=False)
    write_samples(strided, run, tmp_path / "strided.parquet")
    table = pa.Table.from_pandas(frame, schema=SCHEMA, preserve_index=False)
    write_output(
        _parquet_writer(table, content_digest(frame), _KIND[type(run)], run.model_dump_json()),
        tmp_path / "pyarrow.parquet",
    )
    same = (tmp_path / "columns.parquet").read_bytes()
    assert same == (tmp_path / "frame.parquet").read_bytes()
    assert same == (tmp_path / "pyarrow.parquet").read_bytes()
    back = pq.read_table(tmp_path / "strided.parquet").to_pandas()
    assert back.equals(frame.iloc[::2].reset_index(drop=True))


def test_computed_columns_are_stored_plain(tmp_path, samples):
    # a dictionary of float values that hardly repeat would be built and dropped
    write_samples(samples, CASE, tmp_path / "a.parquet")
    row_group = pq.ParquetFile(tmp_path / "a.parquet").metadata.row_group(0)
    encodings = {
        row_group.column(i).path_in_schema: row_group.column(i).encodings
        for i in range(row_group.num_columns)
    }
    assert set(encodings) == set(samples.columns)
    for name, encoding in encodings.items():
        assert not any("DICTIONARY" in e for e in encoding), (name, encoding)


BAD_VALUES = {
    "nan in x": lambda s: s.assign(x=np.where(s.index == 5, np.nan, s.x)),
    "inf in v": lambda s: s.assign(v=np.where(s.index == 7, np.inf, s.v)),
    "null in v": lambda s: s.assign(v=s.v.astype("Float64").mask(s.index == 3)),
    "non-monotonic t": lambda s: s.assign(t=np.where(s.index == 9, 0.0, s.t)),
    "constant t": lambda s: s.assign(t=0.0),
    "reversed rows": lambda s: s.iloc[::-1].reset_index(drop=True),
    "zero rows": lambda s: s.iloc[:0],
    "one row": lambda s: s.iloc[:1],
    "truncated run": lambda s: s.iloc[: len(s) // 2],
}


def test_metadata_holds_nothing_that_varies(tmp_path, samples):
    path = tmp_path / "a.parquet"
    write_samples(samples, CASE, path)
    metadata = stored_metadata(path)
    assert set(metadata) == {
        "piperobot.kind",
        "piperobot.run",
        "piperobot.digest",
        "piperobot.environment",
        "piperobot.versions",
        "piperobot.lock_differences",
    }
    assert metadata["piperobot.environment"] == environment_id()
    differ = json.loads(metadata["piperobot.lock_differences"])
    assert differ == lock_differences() and (differ == {}) == (environment_id() != "unlocked")
    assert "T" in json.loads(metadata["piperobot.run"])


def _bad_file(tmp_path, frame, run=CASE):
    path = tmp_path / "bad.parquet"
    write_samples(frame, run, path)
    return path


@pytest.mark.parametrize("name", BAD_VALUES)
def test_values_no_run_produces_are_refused(tmp_path, samples, name):
    path = _bad_file(tmp_path, BAD_VALUES[name](samples.copy()))
    with pytest.raises(ParquetError) as info:
        read_samples(path)
    assert "\n" not in str(info.value)


@pytest.mark.parametrize("where", [100, 1000, 1900])
def test_overwritten_bytes_fail_the_checksums(tmp_path, samples, where):
    path = tmp_path / "a.parquet"
    write_samples(samples, CASE, path)
    data = bytearray(path.read_bytes())
    data[where : where + 64] = bytes(64)
    path.write_bytes(bytes(data))
    with pytest.raises(ParquetError, match="corrupt"):
        read_samples(path)


@pytest.mark.parametrize(
    "content, expected",
    [
        (b"", "corrupt"),
        (b"PAR1 not really", "corrupt"),
        (os.urandom(4096), "corrupt"),
        (None, "no such file"),
        ("folder", "is a folder"),
    ],
)
def test_files_that_are_not_samples_are_refused(tmp_path, content, expected):
    path = tmp_path / "x.parquet"
    if content == "folder":
        path.mkdir()
    elif content is not None:
        path.write_bytes(content)
    with pytest.raises(ParquetError, match=expected):
        read_samples(path)


def test_truncated_file_is_refused(tmp_path, samples):
    path = tmp_path / "a.parquet"
    write_samples(samples, CASE, path)
    path.write_bytes(path.read_bytes()[:-100])
    with pytest.raises(ParquetError, match="corrupt"):
        read_samples(path)


def test_foreign_parquet_is_refused(tmp_path):
    pd.DataFrame({"t": np.arange(3.0)}).to_parquet(tmp_path / "other.parquet")
    with pytest.raises(ParquetError, match="not a piperobot samples file"):
        read_samples(tmp_path / "other.parquet")
