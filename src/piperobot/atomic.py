"""Writing a file so that no reader ever sees half of it.

Where the bytes go (:func:`write_output`):

- a new path or a regular file is replaced atomically: the bytes go to a
  temporary file beside it, which is renamed over it, so an interrupted run
  never leaves a half-written file under the final name. A new file gets
  the mode the umask gives, a replaced one keeps its mode. (A rename splits
  a hard link: the other names keep the old contents.)
- a symbolic link is followed: its target is written as above, the link
  stays;
- a character device (``/dev/null``) or a FIFO is written through;
- a folder, a path ending in ``/``, a read-only file, a path in a folder
  that cannot be written (a file there too: its replacement is made beside
  it) and anything else are refused with one line.

:func:`check_output` applies the same rules before any work is done, so a
command can refuse a bad path at once instead of after its computation.

Temporary files are named ``.piperobot-<hash of the name>-<random>.tmp`` and
locked while written; a later write to the same name removes the ones left
by a killed run, and only those: regular files, not links, whose lock no
process holds. Nothing else that matches the name is opened.
"""

from __future__ import annotations

import contextlib
import fcntl
import hashlib
import io
import os
import stat
import tempfile
from collections.abc import Callable
from pathlib import Path
from typing import BinaryIO, cast


class OutputError(ValueError):
    """An output path that cannot be written; the message is one line."""


def write_output(data: bytes | Callable[[BinaryIO], object], path: str | Path) -> None:
    """Write ``data`` to ``path`` by the rules of this module's docstring.

    ``data`` is the bytes, or a function that writes them to the binary
    stream it is given (so that a large file goes to the disk as it is made,
    without a copy of it in memory first).

    Raises
    ------
    OutputError
        Naming the path and why it cannot be written.
    """
    text = os.fspath(path)
    target, info = _destination(text)
    if info is not None and (stat.S_ISCHR(info.st_mode) or stat.S_ISFIFO(info.st_mode)):
        try:
            with open(target, "wb") as stream:
                _write(stream, data)
        except OSError as error:
            raise OutputError(f"{text}: {error.strerror}") from None
        return
    try:
        target.parent.mkdir(parents=True, exist_ok=True)
        _replace_atomically(data, target, info)
    except OSError as error:
        where = error.filename or text
        raise OutputError(f"{where}: {error.strerror or error}") from None


def write_text(text: str, path: str | Path) -> None:
    """Write ``text`` as UTF-8 to ``path`` with :func:`write_output`."""
    write_output(text.encode("utf-8"), path)


def check_output(path: str | Path) -> None:
    """Refuse, before any work, a path that :func:`write_output` would refuse.

    Raises
    ------
    OutputError
        Naming the path and why it cannot be written.
    """
    text = os.fspath(path)
    target, info = _destination(text)
    if info is None:
        folder = next((p for p in target.absolute().parents if p.exists()), Path("/"))
        if not folder.is_dir():
            raise OutputError(f"{text}: {folder} is not a folder")
        if not os.access(folder, os.W_OK | os.X_OK):
            raise OutputError(f"{text}: the folder {folder} is not writable")
    elif stat.S_ISREG(info.st_mode):
        # a file is replaced by a new one written beside it, so its folder must be writable
        folder = target.absolute().parent
        if not os.access(folder, os.W_OK | os.X_OK):
            raise OutputError(f"{text}: the folder {folder} is not writable")


def _destination(text: str) -> tuple[Path, os.stat_result | None]:
    """Return the file to write for ``text`` and its status (None: it does not exist)."""
    if not text:
        raise OutputError("empty path")
    if text.endswith(os.sep):
        raise OutputError(f"{text}: ends in '/', a folder; give a file name")
    target = Path(os.path.realpath(text)) if os.path.islink(text) else Path(text)
    try:
        info = target.stat()
    except FileNotFoundError:
        return target, None
    except OSError as error:
        raise OutputError(f"{text}: {error.strerror}") from None
    if stat.S_ISDIR(info.st_mode):
        raise OutputError(f"{text}: is a folder; give a file name")
    if stat.S_ISCHR(info.st_mode) or stat.S_ISFIFO(info.st_mode):
        return target, info
    if not stat.S_ISREG(info.st_mode):
        raise OutputError(f"{text}: not a regular file, character device or FIFO")
    if not info.st_mode & 0o222:
        raise OutputError(f"{text}: is read-only; remove it or make it writable first")
    return target, info


def _write(stream: BinaryIO, data: bytes | Callable[[BinaryIO], object]) -> None:
    """Write the bytes, or let the function write them, each piece through :func:`_write_all`."""
    if callable(data):
        data(cast(BinaryIO, _Pieces(stream)))
    else:
        _write_all(stream, data)


def _write_all(stream: BinaryIO, data: bytes) -> None:
    """Write the bytes; a seam where the tests stop a writer half way."""
    stream.write(data)


class _Pieces(io.RawIOBase):
    """A binary stream that hands every piece written to it to :func:`_write_all`."""

    def __init__(self, stream: BinaryIO) -> None:
        super().__init__()
        self._stream = stream

    def writable(self) -> bool:
        return True

    def write(self, piece) -> int:
        _write_all(self._stream, piece)
        return len(piece)

    def tell(self) -> int:
        return self._stream.tell()


def _replace_atomically(
    data: bytes | Callable[[BinaryIO], object], target: Path, info: os.stat_result | None
) -> None:
    prefix = _temporary_prefix(target)
    remove_stale_temporaries(target)
    fd, tmp = tempfile.mkstemp(dir=target.parent, prefix=prefix, suffix=".tmp")
    try:
        fcntl.flock(fd, fcntl.LOCK_EX)
        if os.stat(tmp).st_ino != os.fstat(fd).st_ino:
            raise OSError(f"temporary file {tmp} was removed while being written")
        if info is not None:
            mode = stat.S_IMODE(info.st_mode)
        else:
            umask = os.umask(0)
            os.umask(umask)
            mode = 0o666 & ~umask
        os.fchmod(fd, mode)
        with os.fdopen(os.dup(fd), "wb") as stream:
            _write(stream, data)
        os.replace(tmp, target)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise
    finally:
        os.close(fd)


def _temporary_prefix(target: Path) -> str:
    digest = hashlib.sha256(target.name.encode("utf-8", "surrogateescape")).hexdigest()[:12]
    return f".piperobot-{digest}-"


def remove_stale_temporaries(target: str | Path) -> list[Path]:
    """Remove temporary files of ``target`` left by killed writers; return them.

    Only a regular file (not a link, FIFO or device) whose lock no process
    holds is removed: it belongs to no running writer. Nothing else is
    opened, so a planted FIFO or link can neither block nor redirect this.
    """
    target = Path(target)
    removed = []
    for candidate in target.parent.glob(_temporary_prefix(target) + "*.tmp"):
        try:
            before = candidate.lstat()
            if not stat.S_ISREG(before.st_mode):
                continue
            fd = os.open(candidate, os.O_RDONLY | os.O_NOFOLLOW | os.O_NONBLOCK)
        except OSError:
            continue
        try:
            now = os.fstat(fd)
            if not stat.S_ISREG(now.st_mode) or now.st_ino != before.st_ino:
                continue  # replaced between the look and the open
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            continue  # a live writer holds it
        else:
            with contextlib.suppress(OSError):
                candidate.unlink()
                removed.append(candidate)
        finally:
            os.close(fd)
    return removed
