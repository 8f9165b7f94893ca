"""Wall time of the pipeline: a cold build of everything but the PDF, and a no-op run.

Each repeat copies the checkout to a fresh folder, runs ``snakemake -c2``
there from nothing, then runs it again with nothing to do. Reported as
medians of ``--repeats`` runs, with the job count of the cold build.

    python benchmarks/bench_pipeline.py [--repeats 5] [--cores 2]
"""

from __future__ import annotations

import argparse
import re
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
from checkout import checkout  # noqa: E402


def timed_snakemake(cwd: Path, cores: int) -> tuple[float, str]:
    start = time.perf_counter()
    result = subprocess.run(
        ["snakemake", f"-c{cores}", "--configfile", "nopdf.yaml"],
        cwd=cwd,
        capture_output=True,
        text=True,
        check=True,
    )
    return time.perf_counter() - start, result.stderr


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--cores", type=int, default=2)
    args = parser.parse_args()
    cold, noop, jobs = [], [], None
    for _ in range(args.repeats):
        with tempfile.TemporaryDirectory() as tmp:
            root = checkout(Path(tmp) / "piperobot")
            (root / "nopdf.yaml").write_text("paper: {pdf: never}\n")
            seconds, log = timed_snakemake(root, args.cores)
            cold.append(seconds)
            jobs = re.search(r"^total\s+(\d+)", log, re.MULTILINE).group(1)
            noop.append(timed_snakemake(root, args.cores)[0])
    print(f"## snakemake -c{args.cores}, everything but the PDF (median of {args.repeats})")
    print(
        f"cold build   {statistics.median(cold):6.2f} s   "
        f"(min {min(cold):.2f}, max {max(cold):.2f}; {jobs} jobs)"
    )
    print(
        f"no-op run    {statistics.median(noop):6.2f} s   "
        f"(min {min(noop):.2f}, max {max(noop):.2f})"
    )


if __name__ == "__main__":
    main()
