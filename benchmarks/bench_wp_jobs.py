"""The work-precision study's jobs: CPU time of each part now, beside the whole study of a base.

The study runs as one job per part (``studies.workprecision.parts``: the
Newmark runs, each solver of ``solve_ivp``, each CVODE method) and one job
that gathers them and searches Newmark's cost of each target. Each part,
the gathering, and the whole study of ``--base`` (default 93cfffc, when it
was one job) run in a process of their own, with this checkout's
interpreter and libraries and each side's ``src`` first on ``PYTHONPATH``;
rounds alternate the sides, and each process reports the CPU time
(``time.process_time``) of its work, imports left out. Printed: per job the
median [range] over ``--rounds``, the longest job, and the sum of the jobs
over the base's whole study:

    python benchmarks/bench_wp_jobs.py [--base 93cfffc] [--rounds 3]
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
from pathlib import Path

from sides import HERE, checked_out, spread

PART = """
import sys, time
from piperobot.config import ModelParams, WorkPrecisionStudy
from piperobot.studies.workprecision import workprecision_part
study, model = WorkPrecisionStudy(), ModelParams()
start = time.process_time()
workprecision_part(study, model, sys.argv[1])
print(time.process_time() - start)
"""
GATHER = """
import time
from piperobot.config import ModelParams, WorkPrecisionStudy
from piperobot.studies.workprecision import gather_workprecision, workprecision_part
study, model = WorkPrecisionStudy(), ModelParams()
parts = [workprecision_part(study, model, part) for part in study.parts]
start = time.process_time()
gather_workprecision(study, model, parts)
print(time.process_time() - start)
"""
WHOLE = """
import time
from piperobot.config import ModelParams, WorkPrecisionStudy
from piperobot.studies.workprecision import workprecision_study
start = time.process_time()
workprecision_study(WorkPrecisionStudy(), ModelParams())
print(time.process_time() - start)
"""


def cpu(src: Path, code: str, *args: str) -> float:
    """CPU seconds that a new process with ``src`` first on the path reports for its work."""
    env = os.environ | {"PYTHONPATH": str(src)}
    out = subprocess.run(
        [sys.executable, "-c", code, *args], env=env, capture_output=True, text=True, check=True
    )
    return float(out.stdout.split()[-1])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--base", default="93cfffc")
    parser.add_argument("--rounds", type=int, default=3)
    args = parser.parse_args()
    sys.path.insert(0, str(HERE / "src"))
    from piperobot.config import WorkPrecisionStudy

    parts = WorkPrecisionStudy().parts
    times: dict[str, list[float]] = {name: [] for name in [*parts, "gather", "base"]}
    with checked_out(args.base) as base:
        for k in range(args.rounds):
            for side in ("now", "base") if k % 2 == 0 else ("base", "now"):
                if side == "base":
                    times["base"].append(cpu(base / "src", WHOLE))
                    continue
                for part in parts:
                    times[part].append(cpu(HERE / "src", PART, part))
                times["gather"].append(cpu(HERE / "src", GATHER))
    print(f"CPU s of each job's work, median [range] of {args.rounds} rounds")
    for name, values in times.items():
        label = f"{args.base} whole study" if name == "base" else name
        print(f"  {label:28} {spread(values, 2)}")
    jobs = [n for n in times if n != "base"]
    medians = {n: statistics.median(times[n]) for n in times}
    longest = max(jobs, key=lambda n: medians[n])
    total = sum(medians[n] for n in jobs)
    print(f"  longest job: {longest}, {medians[longest]:.2f} s")
    print(f"  all jobs together: {total:.2f} s = {total / medians['base']:.2f}x the base")


if __name__ == "__main__":
    main()
