"""What the design command's progress bar costs, beside another commit's.

The map is a 2,000-point one: omega linear from 0.1 to 5 at 500
frequencies, the four default ratios, constant forcing, the default step
sizes and methods (8,000 runs of 100 periods). Each side (``--base``,
default 3996427, checked out with ``git worktree add``, and this checkout)
computes it in a process of its own, with this checkout's interpreter and
libraries, in two ways, timed inside the process: ``design_table`` with the
command's progress bar drawing on a terminal (a stream that says it is one),
and without progress. Rounds alternate the four; reported are the medians
over ``--rounds`` with their ranges, the ratio with/without progress on each
side, and whether the rows were the same:

    python benchmarks/bench_progress.py [--base 3996427] [--rounds 3]
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
from pathlib import Path

from sides import HERE, checked_out, spread

# run in each side's process; prints {"seconds": ..., "digest": ...}
TIMED = """
import io, json, sys, time
from piperobot.config import DesignStudy, ModelParams
from piperobot.io import content_digest
from piperobot.progress import ProgressBar
from piperobot.studies.design import design_points, design_table

class Terminal(io.StringIO):
    def isatty(self):
        return True

study = DesignStudy(omega={"start": 0.1, "stop": 5.0, "num": 500, "spacing": "linear"})
points = design_points(study)
progress = ProgressBar("design", "steps", stream=Terminal()) if sys.argv[1] == "with" else None
start = time.perf_counter()
table = design_table(study, ModelParams(), points, progress)
seconds = time.perf_counter() - start
print(json.dumps({"seconds": seconds, "digest": content_digest(table)}))
"""


def timed(src: Path, how: str) -> dict:
    """Seconds and digest of the table computed ``how`` ("with" or "without" progress)."""
    done = subprocess.run(
        [sys.executable, "-c", TIMED, how],
        env={**os.environ, "PYTHONPATH": str(src)},
        check=True,
        capture_output=True,
        text=True,
    )
    return json.loads(done.stdout)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--base", default="3996427", help="the commit to compare with")
    parser.add_argument("--rounds", type=int, default=3, help="rounds of the four runs")
    args = parser.parse_args()
    with checked_out(args.base) as base:
        sides = {"base": base / "src", "now": HERE / "src"}
        runs = [(side, how) for side in sides for how in ("with", "without")]
        results: dict[tuple[str, str], list[dict]] = {run: [] for run in runs}
        for _ in range(args.rounds):
            for side, how in runs:
                results[side, how].append(timed(sides[side], how))
    digests = {r["digest"] for found in results.values() for r in found}
    print(f"2,000-point design map, in-process seconds: median [range] of {args.rounds} rounds")
    medians = {}
    for (side, how), found in results.items():
        seconds = [r["seconds"] for r in found]
        medians[side, how] = statistics.median(seconds)
        label = f"{side} ({args.base})" if side == "base" else side
        print(f"  {label:<16} {how:<7} progress  {spread(seconds, 2)}")
    for side in ("base", "now"):
        ratio = medians[side, "with"] / medians[side, "without"]
        print(f"  {side}: with/without progress {ratio:.2f}x")
    print(f"  now/base with progress {medians['now', 'with'] / medians['base', 'with']:.2f}x")
    print(f"  the same rows in every run: {len(digests) == 1}")


if __name__ == "__main__":
    main()
