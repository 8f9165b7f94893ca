"""Parquet files of samples: the only module that knows the file format.

Files are written with an explicit schema and carry the validated run
description (a :class:`~piperobot.config.Case` or
:class:`~piperobot.config.ExactRun`) and the package and library versions in
their key-value metadata, never anything that changes between runs.
Writes go to a temporary file that is renamed into place, so an interrupted
run never leaves a half-written file under the final name.
"""

from __future__ import annotations

import json
import os
import tempfile
from importlib.metadata import version
from pathlib import Path

import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq

from piperobot.config import Case, ExactRun

SCHEMA = pa.schema(
    [(name, pa.float64()) for name in ("t", "x", "v", "a", "va", "P", "coef")]
    + [("crossing", pa.bool_())]
)
_LIBRARIES = ("numpy", "pandas", "pyarrow", "pydantic")
_KIND = {Case: "simulation", ExactRun: "exact"}


def library_versions() -> dict[str, str]:
    """Versions of piperobot and the libraries that shape its numbers."""
    return {name: version(name) for name in ("piperobot", *_LIBRARIES)}


def write_samples(samples: pd.DataFrame, run: Case | ExactRun, path: str | Path) -> None:
    """Write samples and their run description to a Parquet file, atomically.

    Parameters
    ----------
    samples : pandas.DataFrame
        Columns of :data:`SCHEMA`, in that order.
    run : Case or ExactRun
        What produced the samples; stored as JSON in the metadata.
    path : str or Path
        Destination; its folder is created if missing.
    """
    path = Path(path)
    table = pa.Table.from_pandas(samples, schema=SCHEMA, preserve_index=False)
    metadata = {
        "piperobot.kind": _KIND[type(run)],
        "piperobot.run": run.model_dump_json(),
        "piperobot.versions": json.dumps(library_versions(), sort_keys=True),
    }
    table = table.replace_schema_metadata(metadata)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    os.close(fd)
    try:
        pq.write_table(table, tmp, compression="zstd")
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def read_samples(path: str | Path) -> tuple[pd.DataFrame, Case | ExactRun]:
    """Read a file written by :func:`write_samples`.

    Returns
    -------
    samples : pandas.DataFrame
        The stored columns.
    run : Case or ExactRun
        The run description, validated again.
    """
    table = pq.read_table(path)
    metadata = read_metadata(path)
    if "piperobot.run" not in metadata:
        raise ValueError("not a piperobot samples file (no run metadata)")
    if not table.schema.remove_metadata().equals(SCHEMA):
        raise ValueError(f"columns are not those of piperobot samples: {table.schema.names}")
    model = Case if metadata.get("piperobot.kind") == "simulation" else ExactRun
    run = model.model_validate_json(metadata["piperobot.run"])
    return table.replace_schema_metadata(None).to_pandas(), run


def read_metadata(path: str | Path) -> dict[str, str]:
    """Return the piperobot key-value metadata of a samples file."""
    raw = pq.read_schema(path).metadata or {}
    return {k.decode(): v.decode() for k, v in raw.items() if k.startswith(b"piperobot.")}
