import json

import numpy as np
import pyarrow.parquet as pq
import pytest

from piperobot.config import Case, ExactRun
from piperobot.exact import exact_samples, solve_exact
from piperobot.io import library_versions, read_metadata, read_samples, write_samples
from piperobot.methods import simulate


def test_round_trip_keeps_values_and_metadata(tmp_path):
    case = Case(steps_per_period=40, method="improved", model={"f": -0.7, "v0": 0.3})
    samples = simulate(case)
    path = tmp_path / "case.parquet"
    write_samples(samples, case, path)
    back, run = read_samples(path)
    assert run == case
    assert back.equals(samples)
    assert list(back.columns) == list(samples.columns)
    metadata = read_metadata(path)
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


def test_metadata_holds_nothing_that_varies(tmp_path):
    case = Case(steps_per_period=40)
    write_samples(simulate(case), case, tmp_path / "a.parquet")
    raw = pq.read_metadata(tmp_path / "a.parquet").metadata
    keys = {k.decode() for k in raw}
    assert keys == {"ARROW:schema", "piperobot.kind", "piperobot.run", "piperobot.versions"}
    text = b" ".join(raw.values()).decode(errors="replace")
    assert str(tmp_path) not in text


def test_interrupted_write_leaves_the_old_file_alone(tmp_path, monkeypatch):
    case = Case(steps_per_period=40)
    path = tmp_path / "a.parquet"
    write_samples(simulate(case), case, path)
    before = path.read_bytes()

    def interrupted(table, where, **kwargs):
        with open(where, "wb") as handle:
            handle.write(b"PAR1 half a file")
        raise KeyboardInterrupt

    monkeypatch.setattr("piperobot.io.pq.write_table", interrupted)
    with pytest.raises(KeyboardInterrupt):
        write_samples(simulate(Case(steps_per_period=80)), case, path)
    assert path.read_bytes() == before
    assert [p.name for p in tmp_path.iterdir()] == ["a.parquet"]


def test_foreign_parquet_is_refused(tmp_path):
    import pandas as pd

    pd.DataFrame({"t": np.arange(3.0)}).to_parquet(tmp_path / "other.parquet")
    with pytest.raises(ValueError, match="not a piperobot samples file"):
        read_samples(tmp_path / "other.parquet")
