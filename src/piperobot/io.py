"""Parquet files of samples and study tables: the only module that knows the file format.

Files are written with an explicit schema and page checksums, and carry the
validated run description (a :class:`~piperobot.config.Case` or
:class:`~piperobot.config.ExactRun`), the environment's name, the package and
library versions and the environment's differences from the lock in their
key-value metadata, never anything that changes between runs. The
bytes reach the disk through :func:`piperobot.atomic.write_output`.

:func:`read_samples` refuses, in one line, a file that is not a piperobot
samples file, fails its checksums, or holds values that no run produces:
non-finite numbers, times that go backwards, or an end other than the run's.
"""

from __future__ import annotations

import hashlib
import json
import os
from collections.abc import Callable, Mapping
from importlib.metadata import version
from pathlib import Path
from typing import TYPE_CHECKING, BinaryIO

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq

from piperobot.atomic import write_output
from piperobot.config import Case, ExactRun
from piperobot.environment import environment_id, lock_differences

if TYPE_CHECKING:
    # imported by the readers, which return frames: a writer of arrays starts without it
    import pandas as pd

#: Named columns of equal length, as :func:`piperobot.numerics.methods.simulate_columns` gives.
Columns = Mapping[str, np.ndarray]

SCHEMA = pa.schema(
    [(name, pa.float64()) for name in ("t", "x", "v", "a", "va", "P", "coef")]
    + [("crossing", pa.bool_())]
)
_LIBRARIES = ("numpy", "pandas", "pyarrow", "pydantic")
_KIND = {Case: "simulation", ExactRun: "exact"}


class ParquetError(ValueError):
    """A samples file or study table that cannot be trusted; the message is one line."""


def library_versions() -> dict[str, str]:
    """Versions of piperobot and the libraries that shape its numbers."""
    return {name: version(name) for name in ("piperobot", *_LIBRARIES)}


def content_digest(frame: pd.DataFrame | Columns) -> str:
    """SHA-256 of a table's content: its column names, kinds, length and values.

    Written by this module into every file and recomputed by the readers, so
    that a file is trusted only with the content our writer gave it: a file
    rewritten by other means (rescaled, with rows added, without page
    checksums) has another digest or none. Numbers are hashed as their
    bytes, one pass over each column without a copy; text as UTF-8. A frame
    and the mapping of its columns to arrays have the same digest.
    """
    columns = _columns(frame)
    rows = len(next(iter(columns.values()))) if columns else len(frame)
    digest = hashlib.sha256(f"{rows} rows".encode())
    for name, values in columns.items():
        if values.dtype.kind in "biuf":
            digest.update(f"\0{name}:{values.dtype.str}\0".encode())
            digest.update(np.ascontiguousarray(values).data.cast("B"))
        else:  # text (the design table's method, say): the dtype varies with pandas
            digest.update(f"\0{name}:text\0".encode())
            digest.update("\0".join(map(str, values)).encode("utf-8", "surrogateescape"))
    return digest.hexdigest()


def _columns(frame: pd.DataFrame | Columns) -> Columns:
    if isinstance(frame, Mapping):
        return frame
    return {name: frame[name].to_numpy() for name in frame.columns}


def _arrow_array(values: np.ndarray, kind: pa.DataType) -> pa.Array:
    """Return an Arrow column (float64 or bool) over a numpy one's buffer.

    Built from the buffer because ``pa.array`` imports pandas to ask whether
    its input is a pandas object: a third of a short command's start.
    """
    if kind == pa.bool_():  # Arrow packs booleans into bits, the first in the lowest
        data = np.packbits(np.asarray(values, dtype=bool), bitorder="little")
    else:
        data = np.ascontiguousarray(values, dtype=np.float64)
    return pa.Array.from_buffers(kind, len(values), [None, pa.py_buffer(data)])


def _samples_writer(
    samples: pd.DataFrame | Columns, run: Case | ExactRun
) -> Callable[[BinaryIO], None]:
    columns = _columns(samples)
    arrays = [_arrow_array(columns[field.name], field.type) for field in SCHEMA]
    table = pa.Table.from_arrays(arrays, schema=SCHEMA)
    return _parquet_writer(table, content_digest(columns), _KIND[type(run)], run.model_dump_json())


def _parquet_writer(
    table: pa.Table, digest: str, kind: str, description: str
) -> Callable[[BinaryIO], None]:
    """Return a function that writes ``table`` as Parquet, with page checksums and fixed metadata.

    The bytes are the same on any stream; :func:`piperobot.atomic.write_output`
    gives it the file, so that a large table is not held in memory twice.
    """
    metadata = {
        "piperobot.kind": kind,
        "piperobot.run": description,
        "piperobot.digest": digest,
        "piperobot.environment": environment_id(),
        "piperobot.versions": json.dumps(library_versions(), sort_keys=True),
        # what makes an environment "unlocked": each pin installed otherwise, or missing
        "piperobot.lock_differences": json.dumps(lock_differences(), sort_keys=True),
    }
    table = table.replace_schema_metadata(metadata)
    # Computed numbers hardly repeat: a dictionary page for them is built, then
    # dropped as too large, at twice the writing time of the plain encoding.
    dictionary_columns = [f.name for f in table.schema if not pa.types.is_floating(f.type)]

    def write(stream: BinaryIO) -> None:
        pq.write_table(
            table,
            stream,
            compression="zstd",
            write_page_checksum=True,
            use_dictionary=dictionary_columns,
        )

    return write


def write_samples(samples: pd.DataFrame | Columns, run: Case | ExactRun, path: str | Path) -> None:
    """Write samples and their run description to a Parquet file.

    Parameters
    ----------
    samples : pandas.DataFrame or mapping of str to ndarray
        The columns of :data:`SCHEMA`, in that order, as a frame or as arrays.
    run : Case or ExactRun
        What produced the samples; stored as JSON in the metadata.
    path : str or Path
        Destination, handled by :func:`piperobot.atomic.write_output`.
    """
    write_output(_samples_writer(samples, run), path)


def read_samples(path: str | Path) -> tuple[pd.DataFrame, Case | ExactRun]:
    """Read and check a file written by :func:`write_samples`.

    Returns
    -------
    samples : pandas.DataFrame
        The stored columns.
    run : Case or ExactRun
        The run description, validated again.

    Raises
    ------
    ParquetError
        One line saying what is wrong with the file.
    """
    table = _read_checked(path)
    metadata = _metadata(table.schema)
    if metadata.get("piperobot.kind") not in ("simulation", "exact"):
        raise ParquetError("not a piperobot samples file (no run metadata)")
    if not table.schema.remove_metadata().equals(SCHEMA):
        raise ParquetError(f"columns are not those of piperobot samples: {table.schema.names}")
    if table.column("crossing").null_count:
        raise ParquetError("the crossing column has missing values")
    model = Case if metadata["piperobot.kind"] == "simulation" else ExactRun
    try:
        run = model.model_validate_json(metadata.get("piperobot.run", ""))
    except ValueError:
        raise ParquetError("its run description is not valid") from None
    samples = table.replace_schema_metadata(None).to_pandas()
    _check_digest(samples, metadata)
    _check_values(samples, run)
    return samples, run


def _metadata(schema: pa.Schema) -> dict[str, str]:
    """Return the ``piperobot.*`` key-value metadata of a schema; refuse it if not text."""
    raw = schema.metadata or {}
    try:
        return {k.decode(): v.decode() for k, v in raw.items() if k.startswith(b"piperobot.")}
    except UnicodeDecodeError:
        raise ParquetError("its piperobot metadata is not UTF-8 text") from None


def _check_digest(frame: pd.DataFrame, metadata: dict[str, str]) -> None:
    stored = metadata.get("piperobot.digest")
    if stored is None:
        raise ParquetError("it carries no content digest: piperobot did not write it")
    if stored != content_digest(frame):
        raise ParquetError("its content does not match the digest piperobot wrote with it")


def _read_checked(path: str | Path) -> pa.Table:
    """Read a Parquet file, verifying its page checksums; refuse in one line."""
    if not os.path.exists(path):
        raise ParquetError("no such file")
    if os.path.isdir(path):
        raise ParquetError("is a folder, not a samples file")
    try:
        return pq.read_table(path, page_checksum_verification=True)
    except (OSError, pa.ArrowException) as error:
        reason = " ".join(str(error).split())[:200]
        raise ParquetError(f"not a readable Parquet file or corrupt ({reason})") from None


def _check_values(samples: pd.DataFrame, run: Case | ExactRun) -> None:
    if len(samples) < 2:
        raise ParquetError(f"{len(samples)} rows; a run has at least 2")
    numbers = samples[[name for name in SCHEMA.names if name != "crossing"]]
    bad = ~np.isfinite(numbers.to_numpy())
    if bad.any():
        row, column = np.argwhere(bad)[0]
        raise ParquetError(f"non-finite {numbers.columns[column]} in row {row}")
    t = samples["t"].to_numpy()
    if (back := np.flatnonzero(np.diff(t) < 0)).size:
        raise ParquetError(f"time goes backwards at row {back[0] + 1}")
    if t[0] != 0.0 or not abs(t[-1] - run.t_end) <= 1e-9 * run.t_end:
        raise ParquetError(
            f"runs from t = {t[0]:g} to {t[-1]:g}; its run spans 0 to {run.t_end:g}"
        )


def write_table(frame: pd.DataFrame, description: str, path: str | Path) -> None:
    """Write a study table (e.g. the design map) to Parquet, atomically.

    Parameters
    ----------
    frame : pandas.DataFrame
        The table; its column types are kept.
    description : str
        JSON of what produced it (the study's settings, and for a chunk its
        number), stored in the metadata with the library versions and
        nothing that varies.
    path : str or Path
        Destination.
    """
    table = pa.Table.from_pandas(frame, preserve_index=False)
    write_output(_parquet_writer(table, content_digest(frame), "table", description), path)


def read_table(path: str | Path) -> tuple[pd.DataFrame, str]:
    """Read a table written by :func:`write_table`, verifying its checksums and digest.

    Returns
    -------
    frame : pandas.DataFrame
        The table.
    description : str
        The JSON it was written with.

    Raises
    ------
    ParquetError
        One line, when the file is missing, corrupt or not such a table.
    """
    table = _read_checked(path)
    metadata = _metadata(table.schema)
    if metadata.get("piperobot.kind") != "table":
        raise ParquetError("not a piperobot table")
    frame = table.replace_schema_metadata(None).to_pandas()
    _check_digest(frame, metadata)
    return frame, metadata.get("piperobot.run", "")
