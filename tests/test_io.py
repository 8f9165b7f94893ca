import json
import os
import stat
import subprocess
import sys

import numpy as np
import pandas as pd
import pytest

from piperobot.config import Case, ExactRun
from piperobot.io import (
    STOP_AT_ENV,
    OutputError,
    SamplesError,
    library_versions,
    read_metadata,
    read_samples,
    remove_stale_temporaries,
    samples_bytes,
    write_output,
    write_samples,
)
from piperobot.numerics.exact import exact_samples, solve_exact
from piperobot.numerics.methods import simulate

CASE = Case(steps_per_period=40, method="improved")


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


def test_metadata_holds_nothing_that_varies(tmp_path, samples):
    path = tmp_path / "a.parquet"
    write_samples(samples, CASE, path)
    metadata = read_metadata(path)
    assert set(metadata) == {"piperobot.kind", "piperobot.run", "piperobot.versions"}
    assert "T" in json.loads(metadata["piperobot.run"])


# --- where the writer writes (issue: no file clobbered) -------------------------------


def test_new_file_gets_the_umask_mode_and_a_replaced_one_keeps_its_mode(tmp_path, samples):
    old = os.umask(0o027)
    try:
        write_samples(samples, CASE, tmp_path / "new.parquet")
    finally:
        os.umask(old)
    assert stat.S_IMODE((tmp_path / "new.parquet").stat().st_mode) == 0o640
    kept = tmp_path / "kept.parquet"
    kept.write_bytes(b"old")
    kept.chmod(0o604)
    write_samples(samples, CASE, kept)
    assert stat.S_IMODE(kept.stat().st_mode) == 0o604
    read_samples(kept)


def test_a_symlink_is_followed_and_stays_a_link(tmp_path, samples):
    target = tmp_path / "target.parquet"
    target.write_bytes(b"old")
    link = tmp_path / "link.parquet"
    link.symlink_to(target)
    write_samples(samples, CASE, link)
    assert link.is_symlink() and read_samples(target)[1] == CASE
    dangling = tmp_path / "dangling.parquet"
    dangling.symlink_to(tmp_path / "made-by-write.parquet")
    write_samples(samples, CASE, dangling)
    assert dangling.is_symlink() and (tmp_path / "made-by-write.parquet").is_file()


def test_character_devices_and_fifos_are_written_through(tmp_path, samples):
    node = tmp_path / "null"
    os.mknod(node, 0o666 | stat.S_IFCHR, os.makedev(1, 3))  # a /dev/null of our own
    write_samples(samples, CASE, node)
    assert stat.S_ISCHR(node.lstat().st_mode)
    fifo = tmp_path / "fifo"
    os.mkfifo(fifo)
    reader = subprocess.Popen(["cat", str(fifo)], stdout=subprocess.PIPE)
    write_samples(samples, CASE, fifo)
    data = reader.communicate(timeout=30)[0]
    assert stat.S_ISFIFO(fifo.lstat().st_mode)
    assert data == samples_bytes(samples, CASE)


@pytest.mark.parametrize(
    "make, expected",
    [
        (lambda p: p.mkdir(), "is a folder"),
        (lambda p: (p.write_bytes(b"keep"), p.chmod(0o444)), "is read-only"),
    ],
)
def test_folders_and_read_only_files_are_refused_untouched(tmp_path, samples, make, expected):
    path = tmp_path / "out.parquet"
    make(path)
    before = path.read_bytes() if path.is_file() else None
    with pytest.raises(OutputError, match=expected):
        write_samples(samples, CASE, path)
    assert (path.read_bytes() if path.is_file() else None) == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out.parquet"]


@pytest.mark.parametrize("suffix", ["newdir/", ""])
def test_trailing_slash_and_empty_path_are_refused(tmp_path, samples, suffix):
    path = f"{tmp_path}/{suffix}" if suffix else ""
    with pytest.raises(OutputError):
        write_output(b"x", path)
    assert list(tmp_path.iterdir()) == []


def test_unwritable_places_give_one_line(tmp_path, samples):
    (tmp_path / "file").write_text("")
    for path in (tmp_path / "file" / "sub.parquet", tmp_path / ("n" * 250 + ".parquet")):
        with pytest.raises(OutputError) as info:
            write_samples(samples, CASE, path)
        assert "\n" not in str(info.value)


def _killed_writer(path, point="write"):
    """Write in a child process that the test hook kills half-way (as SIGKILL would)."""
    code = (
        "import sys; from piperobot import Case, simulate, write_samples\n"
        "case = Case(steps_per_period=40)\n"
        "write_samples(simulate(case), case, sys.argv[1])\n"
    )
    env = dict(os.environ, **{STOP_AT_ENV: point})
    result = subprocess.run([sys.executable, "-c", code, str(path)], env=env, timeout=60)
    assert result.returncode == -9


def test_killed_write_leaves_the_old_file_and_the_next_write_cleans_up(tmp_path, samples):
    path = tmp_path / "a.parquet"
    write_samples(samples, CASE, path)
    before = path.read_bytes()
    _killed_writer(path)
    assert path.read_bytes() == before
    leftovers = [p for p in tmp_path.iterdir() if p.name.endswith(".tmp")]
    assert len(leftovers) == 1
    write_samples(samples, CASE, path)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.parquet"]


def test_a_temporary_file_in_use_is_not_removed(tmp_path, samples):
    import fcntl

    path = tmp_path / "a.parquet"
    _killed_writer(path)
    (leftover,) = [p for p in tmp_path.iterdir() if p.name.endswith(".tmp")]
    with open(leftover, "rb") as handle:
        fcntl.flock(handle, fcntl.LOCK_EX)  # as a live writer holds it
        assert remove_stale_temporaries(path) == []
        assert leftover.exists()
    assert remove_stale_temporaries(path) == [leftover]


# --- what the reader refuses (issue: bad data is not science) -------------------------


def _bad_file(tmp_path, frame, run=CASE):
    path = tmp_path / "bad.parquet"
    path.write_bytes(samples_bytes(frame, run))
    return path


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


@pytest.mark.parametrize("name", BAD_VALUES)
def test_values_no_run_produces_are_refused(tmp_path, samples, name):
    path = _bad_file(tmp_path, BAD_VALUES[name](samples.copy()))
    with pytest.raises(SamplesError) as info:
        read_samples(path)
    assert "\n" not in str(info.value)


@pytest.mark.parametrize("where", [100, 1000, 1900])
def test_overwritten_bytes_fail_the_checksums(tmp_path, samples, where):
    path = tmp_path / "a.parquet"
    write_samples(samples, CASE, path)
    data = bytearray(path.read_bytes())
    data[where : where + 64] = bytes(64)
    path.write_bytes(bytes(data))
    with pytest.raises(SamplesError, match="corrupt"):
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
    with pytest.raises(SamplesError, match=expected):
        read_samples(path)


def test_truncated_file_is_refused(tmp_path, samples):
    path = tmp_path / "a.parquet"
    write_samples(samples, CASE, path)
    path.write_bytes(path.read_bytes()[:-100])
    with pytest.raises(SamplesError, match="corrupt"):
        read_samples(path)


def test_foreign_parquet_is_refused(tmp_path):
    pd.DataFrame({"t": np.arange(3.0)}).to_parquet(tmp_path / "other.parquet")
    with pytest.raises(SamplesError, match="not a piperobot samples file"):
        read_samples(tmp_path / "other.parquet")
