"""A command's first second: short ``piperobot`` commands beside another commit's, whole processes.

The other commit (``--base``, default 3996427, the code before the commands
imported only what they use) is checked out with ``git worktree add`` into a
temporary folder; both sides run with this checkout's interpreter and
libraries, each with its own ``src`` first on ``PYTHONPATH``, so only
piperobot's code differs. Each round runs every command base, then now,
each in a new process; reported are the medians of ``--rounds`` counted
rounds (after one that is not counted) with their ranges, of the wall time
and of the CPU time (user + system, which a shared machine disturbs less),
and the ratio now/base of the medians. Commands (each short, so that its start is what
is timed):

- ``simulate``: 10 steps (one period) to a Parquet file;
- ``exact``: one period at 10 points to a Parquet file;
- ``metrics``: of the simulate command's file;
- ``design``: a 4-point map (2 frequencies, 2 ratios, one step size, 5 periods);
- ``check-config``: the paper's config.yaml;
- ``--help``.

Run it on an otherwise idle machine:

    python benchmarks/bench_start.py [--base 3996427] [--rounds 15]
"""

from __future__ import annotations

import argparse
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from sides import HERE, checked_out, spread

LAUNCH = "import sys; from piperobot.cli import main; sys.exit(main())"
KINDS = ("wall", "CPU")


def commands(out: Path) -> dict[str, list[str]]:
    """Each command's arguments, writing into ``out``."""
    samples = str(out / "samples.parquet")
    return {
        "simulate": [
            *("simulate", "--steps-per-period", "10", "--periods", "1"),
            *("--method", "improved", "--out", samples),
        ],
        "exact": ["exact", "--periods", "1", "--points-per-period", "10", "--out", str(out / "e")],
        "metrics": ["metrics", samples],
        "design": [
            *("design", "--omega-num", "2", "--h-ratio", "0.1", "0.5"),
            *("--steps-per-period", "40", "--periods", "5", "--out", str(out / "d")),
        ],
        "check-config": ["check-config", str(HERE / "config.yaml")],
        "--help": ["--help"],
    }


def run(src: Path, arguments: list[str]) -> tuple[float, float]:
    """Wall and CPU (user + system) seconds of one command in a new process, ``src`` first
    on the path."""
    env = {**os.environ, "PYTHONPATH": str(src)}
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    subprocess.run(
        [sys.executable, "-c", LAUNCH, *arguments],
        env=env,
        cwd=HERE,
        check=True,
        stdout=subprocess.DEVNULL,
    )
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return wall, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--base", default="3996427", help="the commit to compare with")
    parser.add_argument("--rounds", type=int, default=15, help="counted rounds")
    args = parser.parse_args()
    with checked_out(args.base) as base, tempfile.TemporaryDirectory() as scratch:
        sides = {"base": base / "src", "now": HERE / "src"}
        todo = commands(Path(scratch))
        times = {(kind, name): {side: [] for side in sides} for kind in KINDS for name in todo}
        for round_ in range(args.rounds + 1):
            for name, arguments in todo.items():
                for side, src in sides.items():
                    measured = run(src, arguments)
                    if round_:  # the first round warms the caches
                        for kind, seconds in zip(KINDS, measured, strict=True):
                            times[kind, name][side].append(seconds)
    print(f"whole processes, seconds: median [range] of {args.rounds} rounds")
    print(f"{'command':<20} {'base ' + args.base:>22} {'now':>22}  now/base")
    for (kind, name), sides_times in times.items():
        cells = [spread(t) for t in sides_times.values()]
        ratio = statistics.median(sides_times["now"]) / statistics.median(sides_times["base"])
        print(f"{name + ', ' + kind:<20} {cells[0]:>22} {cells[1]:>22}  {ratio:.2f}x")


if __name__ == "__main__":
    main()
