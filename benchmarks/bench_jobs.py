"""A job's fixed cost: what a workflow script's process spends before its work, beside a base.

Every job of the pipeline is a new Python process that runs the
``script:`` of its rule. Before the script's first line of work it pays:

- the interpreter's start (``python -c pass``);
- Snakemake's preamble, which unpickles the job's ``snakemake`` object
  (``pickle``, ``snakemake.logging``, ``snakemake.iocontainers`` and
  ``snakemake.script``, which the pickle names);
- the script's own imports (its top-level ``import`` statements, read from
  the script);
- the environment's name (``environment_id``: the installed distributions
  against the lock), which every writer of Parquet or the PDF puts in.

Each part is timed as a whole process that stops after it (the start, the
preamble, then the preamble and a script's imports, then with the
environment's name too), for each script of
``workflow/scripts`` of this checkout and of ``--base`` (default 3996427,
checked out with ``git worktree add``), with this checkout's interpreter and
libraries and each side's ``src`` first on ``PYTHONPATH``. Rounds alternate
the sides; reported are medians over ``--rounds`` (after one round that is
not counted), in milliseconds of CPU (user + system), each part as the
difference of two processes of the same round, and the ratio now/base of
each script's total. What a script
imports lazily while it works (pandas where it builds a frame) is part of
its work, not of this table:

    python benchmarks/bench_jobs.py [--base 3996427] [--rounds 5]
"""

from __future__ import annotations

import argparse
import ast
import os
import resource
import statistics
import subprocess
import sys
from pathlib import Path

from sides import HERE, checked_out

PREAMBLE = (
    "import pickle; from snakemake.logging import logger; "
    "from snakemake.iocontainers import Snakemake; import snakemake.script"
)
ENVIRONMENT = "from piperobot.environment import environment_id; environment_id()"


def script_imports(path: Path) -> str:
    """The top-level import statements of a workflow script, as one line of code."""
    tree = ast.parse(path.read_text())
    found = [n for n in tree.body if isinstance(n, ast.Import | ast.ImportFrom)]
    return "; ".join(ast.unparse(node) for node in found) or "pass"


def run(src: Path, code: str) -> float:
    """CPU seconds (user + system) of a new process running ``code`` with ``src`` first on the
    path: on a shared machine they vary far less than its wall time."""
    env = {**os.environ, "PYTHONPATH": str(src)}
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    subprocess.run([sys.executable, "-c", code], env=env, cwd=HERE, check=True)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--base", default="3996427", help="the commit to compare with")
    parser.add_argument("--rounds", type=int, default=5, help="counted rounds")
    args = parser.parse_args()
    scripts = sorted(p.name for p in (HERE / "workflow" / "scripts").glob("*.py"))
    with checked_out(args.base) as base:
        roots = {"base": base, "now": HERE}
        # (side, what) -> code; the start and the preamble are every script's
        codes = {}
        for side, root in roots.items():
            codes[side, "start"] = "pass"
            codes[side, "preamble"] = PREAMBLE
            for name in scripts:
                path = root / "workflow" / "scripts" / name
                imports = f"{PREAMBLE}; {script_imports(path)}" if path.exists() else None
                if imports:
                    codes[side, name] = imports
                    codes[side, name, "environment"] = f"{imports}; {ENVIRONMENT}"
        times: dict[tuple, list[float]] = {key: [] for key in codes}
        for round_ in range(args.rounds + 1):
            found = {key: run(roots[key[0]] / "src", code) for key, code in codes.items()}
            if round_:  # the first round warms the caches
                for key, seconds in found.items():
                    times[key].append(seconds)

    def ms(side: str, later: tuple, earlier: tuple | None = None) -> float:
        """Median over the rounds of a process's CPU ms, less that of ``earlier`` in the round."""
        base = times[earlier] if earlier else [0.0] * len(times[later])
        return statistics.median(a - b for a, b in zip(times[later], base, strict=True)) * 1e3

    print(f"CPU ms before a job's work, medians of {args.rounds} rounds: base {args.base} / now")
    for what in ("start", "preamble"):
        earlier = None if what == "start" else "start"
        cells = [ms(side, (side, what), earlier and (side, earlier)) for side in roots]
        print(f"  {what:<26} {cells[0]:5.0f} / {cells[1]:<5.0f}")
    print(f"  {'script':<26} {'imports':>13} {'env id':>11} {'total':>13}   now/base")
    for name in scripts:
        if ("now", name) not in times or ("base", name) not in times:
            continue
        row = []
        for side in roots:
            imports = ms(side, (side, name), (side, "preamble"))
            environment = ms(side, (side, name, "environment"), (side, name))
            row.append((imports, environment, ms(side, (side, name, "environment"))))
        (bi, be, bt), (ni, ne, nt) = row
        print(
            f"  {name:<26} {bi:5.0f} / {ni:<5.0f} {be:4.0f} / {ne:<4.0f} "
            f"{bt:5.0f} / {nt:<5.0f}   {nt / bt:.2f}x"
        )


if __name__ == "__main__":
    main()
