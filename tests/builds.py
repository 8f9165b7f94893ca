"""Whole Snakemake builds in copies of this checkout, for the tests that need them."""

import shutil
import subprocess
import sys
from pathlib import Path

import yaml
from checkout import REPO, checkout

from piperobot.configfile import read_config_files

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


def small_checkout(dest: Path) -> Path:
    """A checkout whose config.yaml is the paper's with tests/small.yaml merged over it.

    The small study has the paper's four cases and every study, so a build
    makes every kind of output, PDF included, in a fraction of the time.
    """
    root = checkout(dest)
    small = read_config_files([REPO / "config.yaml", REPO / "tests" / "small.yaml"])
    (root / "config.yaml").write_text(yaml.safe_dump(small, sort_keys=False))
    return root


def built_copy(small_builds, dest: Path) -> Path:
    """A fresh small checkout with the results of a finished small build (only what a change
    touches reruns)."""
    root = small_checkout(dest)
    shutil.copytree(small_builds[1] / "results", root / "results")
    shutil.copytree(small_builds[1] / ".snakemake", root / ".snakemake")
    return root
