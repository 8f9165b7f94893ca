"""Whole Snakemake builds in copies of this checkout, for the tests that need them."""

import shutil
import subprocess
import sys
from pathlib import Path

from checkout import checkout

NO_PDF = "paper: {pdf: never}\n"
ALWAYS = "paper: {pdf: always}\n"
EXTRA_CASE = "cases:\n  extra:\n    - {steps_per_period: 160, method: improved}\n"
#: The snakemake of the Python that runs the tests, whatever is first on PATH.
SNAKEMAKE = [sys.executable, "-m", "snakemake"]


def snakemake(cwd: Path, *args: str, check: bool = True, env=None) -> subprocess.CompletedProcess:
    result = subprocess.run(
        [*SNAKEMAKE, "-c2", *args], cwd=cwd, capture_output=True, text=True, timeout=900, env=env
    )
    if check and result.returncode != 0:
        raise AssertionError(f"snakemake {args} failed:\n{result.stdout}\n{result.stderr}")
    return result


def result_files(root: Path) -> dict[str, bytes]:
    results = root / "results"
    return {
        str(p.relative_to(results)): p.read_bytes()
        for p in sorted(results.rglob("*"))
        if p.is_file() and "logs" not in p.relative_to(results).parts
    }


def planned_jobs(cwd: Path, *args: str) -> dict[str, int]:
    """Rule name -> job count that a dry run would execute."""
    out = snakemake(cwd, "-n", "--quiet", "rules", *args).stdout
    jobs = {}
    for line in out.splitlines():
        parts = line.split()
        if len(parts) == 2 and parts[1].isdigit() and parts[0] not in ("total", "job"):
            jobs[parts[0]] = int(parts[1])
    return jobs


def built_copy(two_builds, dest: Path) -> Path:
    """A fresh checkout with the results of a finished build: only what a change touches reruns."""
    root = checkout(dest)
    shutil.copytree(two_builds[1] / "results", root / "results")
    shutil.copytree(two_builds[1] / ".snakemake", root / ".snakemake")
    return root
