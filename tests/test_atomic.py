"""The atomic writer (atomic): where the bytes go, what is refused, killed writers."""

import os
import stat
import subprocess
import sys

import pytest

from piperobot.atomic import OutputError, remove_stale_temporaries, write_output
from piperobot.config import Case
from piperobot.io import read_samples, write_samples
from piperobot.numerics.methods import simulate

CASE = Case(steps_per_period=40, method="improved")


@pytest.fixture(scope="module")
def samples():
    return simulate(CASE)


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
    write_samples(samples, CASE, tmp_path / "file.parquet")
    assert data == (tmp_path / "file.parquet").read_bytes()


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


#: A writer killed half way, as SIGKILL would: the test patches the writer's
#: seam in a child process, so the product carries no test hook.
KILLED_WRITER = """
import os, sys
import piperobot.atomic as atomic
from piperobot import Case, simulate, write_samples

def write_half_then_die(stream, data):
    stream.write(data[: len(data) // 2])
    stream.flush()
    os.kill(os.getpid(), 9)

atomic._write_all = write_half_then_die
case = Case(steps_per_period=40)
write_samples(simulate(case), case, sys.argv[1])
"""


def _killed_writer(path):
    result = subprocess.run([sys.executable, "-c", KILLED_WRITER, str(path)], timeout=60)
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
