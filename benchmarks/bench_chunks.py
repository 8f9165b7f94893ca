"""Long cases in a chunk: the chunk job's path beside the same cases through the single-case loop.

For each chunk, in one process, in alternation (each first in turn) over
``--rounds`` rounds after one that is not counted:

- ``chunk``: :func:`piperobot.chunkjob.simulate_and_score`, what a
  ``simulate_chunk`` job runs (each case where it runs fastest);
- ``loop``: the same cases one after the other through ``simulate`` and
  ``compute_metrics``, what their jobs of their own would run.

The chunks: every chunk of ``configs/design-large.yaml`` (50 cases of 1,000
steps each), and chunks of 1, 2 and 50 cases of 2x10^4 to 1.5x10^6 steps
(100 periods at 200 to 15,000 steps per period, spaced evenly in log, the
methods in turn). Reported are the medians with their ranges and the ratio
chunk/loop of the medians (target: at most 1.2). Beside them, the three
costs :func:`~piperobot.chunkjob.batch_members` weighs, measured here: a
step of the loop, a step of the batch solver with one case, and what a
case-step adds in a batch of a thousand cases.

    python benchmarks/bench_chunks.py [--rounds 4]
"""

from __future__ import annotations

import argparse
import statistics
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from piperobot import chunkjob
from piperobot.config import Case
from piperobot.configfile import plan_config_files
from piperobot.metrics import compute_metrics
from piperobot.numerics.batch import simulate_batch
from piperobot.numerics.methods import simulate

HERE = Path(__file__).resolve().parents[1]


def long_cases(count: int) -> list[Case]:
    """``count`` cases of 2x10^4 to 1.5x10^6 steps, 100 periods each."""
    steps = np.geomspace(200, 15_000, count).round().astype(int) if count > 1 else [15_000]
    methods = ("improved", "conventional")
    return [
        Case(steps_per_period=int(n), periods=100, method=methods[k % 2])
        for k, n in enumerate(steps)
    ]


def chunks() -> dict[str, list[Case]]:
    """The chunks timed, by name."""
    plan = plan_config_files([HERE / "config.yaml", HERE / "configs" / "design-large.yaml"])
    found = {
        f"design-large chunk {k}": [plan.cases[i] for i in ids]
        for k, ids in enumerate(plan.chunks)
    }
    for count in (1, 2, 50):
        found[f"{count} long case{'s' * (count > 1)}"] = long_cases(count)
    return found


def seconds(work: Callable[[Any], object], argument: Any) -> float:
    start = time.perf_counter()
    work(argument)
    return time.perf_counter() - start


def chunk_job(cases: list[Case]) -> None:
    for _ in chunkjob.simulate_and_score(cases):
        pass


def loop(cases: list[Case]) -> None:
    for case in cases:
        compute_metrics(simulate(case), case)


def costs() -> str:
    """The three costs batch_members weighs, in microseconds, measured now."""
    one = Case(steps_per_period=2000, periods=100, method="improved")
    many = [
        Case(steps_per_period=100, periods=10, method="improved", model={"h2": 0.05 + k * 1e-4})
        for k in range(1000)
    ]
    loop_step = statistics.median(seconds(simulate, one) for _ in range(3)) / 2e5
    batch_step = statistics.median(seconds(simulate_batch, [one]) for _ in range(3)) / 2e5
    # 1000 steps of the batch, less their cost as steps, over the 10^6 case-steps
    batch_many = statistics.median(seconds(simulate_batch, many) for _ in range(3))
    batch_case = (batch_many - 1000 * batch_step) / 1e6
    return (
        f"a loop step {loop_step * 1e6:.2f} us; a batch step, one case, {batch_step * 1e6:.1f} us "
        f"({batch_step / loop_step:.0f} loop steps; BATCH_STEP_COST = "
        f"{chunkjob.BATCH_STEP_COST:g}); a case-step of a batch of 1000 "
        f"{batch_case * 1e6:.3f} us ({batch_case / loop_step:.3f}; BATCH_CASE_STEP_COST = "
        f"{chunkjob.BATCH_CASE_STEP_COST:g})"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=4, help="rounds of every chunk")
    args = parser.parse_args()
    found = chunks()
    times: dict[str, dict[str, list[float]]] = {n: {"chunk": [], "loop": []} for n in found}
    for round_ in range(args.rounds + 1):
        for name, cases in found.items():
            # each first in turn: the first to allocate a long case's arrays pays more
            order = [("chunk", chunk_job), ("loop", loop)][:: 1 if round_ % 2 else -1]
            for side, work in order:
                measured = seconds(work, cases)
                if round_:  # the first round warms the caches
                    times[name][side].append(measured)
    print(f"seconds in one process, median [range] of {args.rounds} rounds")
    print(f"{'chunk':<22} {'chunk job':>20} {'loop':>20}  chunk/loop")
    for name, sides in times.items():
        cells = [f"{statistics.median(t):.2f} [{min(t):.2f}-{max(t):.2f}]" for t in sides.values()]
        ratio = statistics.median(sides["chunk"]) / statistics.median(sides["loop"])
        print(f"{name:<22} {cells[0]:>20} {cells[1]:>20}  {ratio:.2f}")
    print(costs())


if __name__ == "__main__":
    main()
