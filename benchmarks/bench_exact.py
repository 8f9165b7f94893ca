"""The exact solution's engine against another commit's, measured side by side in one run.

Checks the commit ``--base`` (default f0a1305, the code before the closed
form had one engine) out with ``git worktree add`` into a temporary folder,
and times each task there and here, in fresh processes that import their
own checkout's ``src``:

- ``exact``: ``solve_exact`` of the paper's model over MAX_PERIODS
  (100,000) periods, the longest run the configuration admits;
- ``chunk``: the exact part of a 500-point design chunk
  (``exact_drifts_batch``, 125 omegas in [0.1, 5] x 4 h_ratios, 100
  periods, as ``bench_batch.py`` part 4), on the linear and the
  logarithmic omega grid (the median of 5 calls in each process);
- ``stepping``: ``bench_core.py``'s stepping, ``step_loop`` of the improved
  method over 10^6 steps.

Every round runs each task once on both sides, the side that goes first
alternating from round to round, so that a slow moment of the (shared)
machine hits both. The table gives each side's median and range over the
rounds and the median and range of the per-round ratio, here / base, and
how far the two sides' results are apart.

    python benchmarks/bench_exact.py [--repeats 5] [--base f0a1305] [--tasks exact,chunk,stepping]
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parents[1]
TASKS = ("exact", "chunk-linear", "chunk-log", "stepping")
CHUNK_OMEGAS = 125
CHUNK_H_RATIOS = (0.05, 0.1, 0.2, 0.5)
CHUNK_PERIODS = 100
CHUNK_CALLS = 5


def run_task(task: str, out: Path) -> float:
    """Time ``task`` with the piperobot on sys.path; save its result to ``out``."""
    from piperobot.config import MAX_PERIODS, Case, ModelParams
    from piperobot.numerics.exact import solve_exact
    from piperobot.numerics.methods import step_loop
    from piperobot.numerics.steady import exact_drifts_batch

    if task == "exact":
        p = ModelParams()
        solve_exact(p, 10 * p.period)  # warm: the first call pays for lazy set-ups
        start = time.perf_counter()
        solution = solve_exact(p, MAX_PERIODS * p.period)
        seconds = time.perf_counter() - start
        t = np.linspace(0.0, solution.t_end, 100_001)
        x, v, _ = solution(t)
        np.savez(out, starts=solution.starts, x_starts=solution.x_starts, x=x, v=v)
        return seconds
    if task.startswith("chunk"):
        grid = np.linspace if task == "chunk-linear" else np.geomspace
        points = [
            ModelParams(omega=float(w), f=1.0, h1=1.0, h2=r)
            for w in grid(0.1, 5.0, CHUNK_OMEGAS)
            for r in CHUNK_H_RATIOS
        ]
        exact_drifts_batch(points, CHUNK_PERIODS)
        times = []
        for _ in range(CHUNK_CALLS):
            start = time.perf_counter()
            last, steady = exact_drifts_batch(points, CHUNK_PERIODS)
            times.append(time.perf_counter() - start)
        np.savez(out, last=last, steady=steady)
        return statistics.median(times)
    case = Case(steps_per_period=100_000, periods=10.0, method="improved")
    step_loop(Case(steps_per_period=100, periods=1.0, method="improved"))
    start = time.perf_counter()
    record = step_loop(case)
    seconds = time.perf_counter() - start
    np.savez(out, **{name: np.frombuffer(getattr(record, name)) for name in "txva"})
    return seconds


def in_process(src: Path, task: str, out: Path) -> float:
    """Run ``task`` in a new process that imports piperobot from ``src``."""
    env = dict(os.environ, PYTHONPATH=str(src))
    command = [sys.executable, __file__, "--worker", task, "--src", str(src), "--out", str(out)]
    done = subprocess.run(command, env=env, check=True, capture_output=True, text=True)
    return float(json.loads(done.stdout.strip().splitlines()[-1])["seconds"])


def difference(task: str, base: Path, here: Path) -> str:
    """How far the results of the two sides are apart, in words."""
    a, b = np.load(base), np.load(here)
    if task == "exact":
        if a["starts"].shape != b["starts"].shape:
            return f"phases {len(a['starts'])} vs {len(b['starts'])}"
        starts = np.max(np.abs(a["starts"] - b["starts"]) / np.maximum(a["starts"], 1e-300))
        x = np.max(np.abs(a["x"] - b["x"])) / np.max(np.abs(a["x"]))
        v = np.max(np.abs(a["v"] - b["v"])) / np.max(np.abs(a["v"]))
        return (
            f"{len(a['starts'])} phases each; switch times {starts:.1e} rel, "
            f"x {x:.1e} and v {v:.1e} of their max"
        )
    names = a.files
    if all(np.array_equal(a[n], b[n], equal_nan=True) for n in names):
        return "identical"
    worst = max(float(np.nanmax(np.abs(a[n] - b[n]) / np.abs(a[n]))) for n in names)
    return f"max rel diff {worst:.1e}"


def worktree(base: str, folder: Path) -> Path:
    """Check ``base`` out into ``folder`` (detached) and return its ``src``."""
    subprocess.run(
        ["git", "-C", str(HERE), "worktree", "add", "--detach", str(folder), base],
        check=True,
        capture_output=True,
    )
    return folder / "src"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--base", default="f0a1305")
    parser.add_argument("--tasks", default="exact,chunk,stepping")
    parser.add_argument("--worker", choices=TASKS, help=argparse.SUPPRESS)
    parser.add_argument("--src", type=Path, help=argparse.SUPPRESS)
    parser.add_argument("--out", type=Path, help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.worker:
        sys.path.insert(0, str(args.src))
        print(json.dumps({"seconds": run_task(args.worker, args.out)}))
        return
    wanted = args.tasks.split(",")
    tasks = [t for t in TASKS if t in wanted or t.split("-")[0] in wanted]
    with tempfile.TemporaryDirectory(prefix="bench-exact-") as tmp:
        folder = Path(tmp) / "base"
        sides = {"base": worktree(args.base, folder), "here": HERE / "src"}
        try:
            times = {(task, side): [] for task in tasks for side in sides}
            for round_ in range(args.repeats):
                order = list(sides) if round_ % 2 == 0 else list(sides)[::-1]
                for task in tasks:
                    for side in order:
                        out = Path(tmp) / f"{task}-{side}.npz"
                        times[task, side].append(in_process(sides[side], task, out))
            print(
                f"## here ({HERE.name}) against {args.base}, {args.repeats} rounds, "
                "alternating (seconds: median [range])"
            )
            print(f"{'task':14s} {'base':>22s} {'here':>22s} {'here / base':>22s}  results")
            for task in tasks:
                base, here = times[task, "base"], times[task, "here"]
                ratios = [h / b for h, b in zip(here, base, strict=True)]
                cells = [
                    f"{statistics.median(v):8.3f} [{min(v):.3f}, {max(v):.3f}]"
                    for v in (base, here)
                ]
                ratio = f"{statistics.median(ratios):6.2f} [{min(ratios):.2f}, {max(ratios):.2f}]"
                where = (Path(tmp) / f"{task}-base.npz", Path(tmp) / f"{task}-here.npz")
                print(
                    f"{task:14s} {cells[0]:>22s} {cells[1]:>22s} {ratio:>22s}  "
                    f"{difference(task, *where)}"
                )
        finally:
            subprocess.run(
                ["git", "-C", str(HERE), "worktree", "remove", "--force", str(folder)],
                check=False,
                capture_output=True,
            )


if __name__ == "__main__":
    main()
