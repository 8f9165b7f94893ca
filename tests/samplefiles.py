"""The bytes of a samples file, for the tests that compare or alter them."""

import tempfile
from pathlib import Path

from piperobot.io import write_samples


def samples_bytes(samples, run) -> bytes:
    """The bytes :func:`piperobot.io.write_samples` gives the file of ``samples`` and ``run``."""
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "samples.parquet"
        write_samples(samples, run, path)
        return path.read_bytes()
