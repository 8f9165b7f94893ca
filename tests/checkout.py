"""A working copy of this checkout in another folder, without generated files.

Used by the pipeline tests and by ``benchmarks/bench_pipeline.py``.
"""

from __future__ import annotations

import shutil
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
GENERATED = shutil.ignore_patterns(
    ".git",
    ".venv",
    ".setup.lock",
    "results",
    ".snakemake",
    "__pycache__",
    "*.egg-info",
    ".pytest_cache",
    ".ruff_cache",
    ".hypothesis",
)


def checkout(dest: Path) -> Path:
    """Copy the sources of this repository to ``dest`` and return it."""
    shutil.copytree(REPO, dest, ignore=GENERATED)
    return dest
