"""Speed of the simulation core, measured side by side in one run.

1. Improved Newmark stepping over 1e6 steps against a plain Python loop of
   the same step (``newmark_step`` called in a loop, four lists appended),
   and against the same loop with the step's arithmetic written inline. The
   ratio of ``step_loop`` to the inline loop is the cost of keeping the
   formula in one function (target: at most 1.3).
2. The exact solution over 200 periods against scipy's ``solve_ivp``
   (DOP853, terminal events at v = 0, rtol 1e-12), with their agreement.

Every timing is the median of ``--repeats`` runs; the candidates alternate
within each round so that a slow moment of the machine hits all of them.

    python benchmarks/bench_core.py [--repeats 9]
"""

from __future__ import annotations

import argparse
import math
import statistics
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
from reference_ivp import solve_ivp_reference  # noqa: E402

from piperobot.config import Case, ModelParams  # noqa: E402
from piperobot.numerics.exact import solve_exact  # noqa: E402
from piperobot.numerics.integrators import newmark_step  # noqa: E402
from piperobot.numerics.methods import simulate, step_loop  # noqa: E402

N_STEPS = 1_000_000
STEP_CASE = Case(steps_per_period=100_000, periods=N_STEPS / 100_000, method="improved")


def plain_loop(n: int, T: float, c: float, f: float, omega: float) -> list:
    """Reference: the Newmark step called n times, results kept in lists."""
    t = x = v = a = 0.0
    ts, xs, vs, as_ = [t], [x], [v], [a]
    sin = math.sin
    for _ in range(n):
        t = t + T
        x, v, a = newmark_step(x, v, a, T, c, f * sin(omega * t))
        ts.append(t)
        xs.append(x)
        vs.append(v)
        as_.append(a)
    return ts


def inline_loop(n: int, T: float, c: float, f: float, omega: float) -> list:
    """Reference: the same step with its arithmetic written into the loop."""
    t = x = v = a = 0.0
    sin = math.sin
    ts, xs, vs, as_ = [t], [x], [v], [a]
    for _ in range(n):
        t1 = t + T
        a1 = (f * sin(omega * t1) - c * (v + 0.5 * T * a)) / (1.0 + 0.5 * T * c)
        v1 = v + T * (0.5 * a + 0.5 * a1)
        x = x + T * v + T * T * (0.25 * a + 0.25 * a1)
        t, v, a = t1, v1, a1
        ts.append(t)
        xs.append(x)
        vs.append(v)
        as_.append(a)
    return ts


def timed(fn, *args) -> tuple[float, object]:
    start = time.perf_counter()
    result = fn(*args)
    return time.perf_counter() - start, result


def bench_stepping(repeats: int) -> None:
    p, T = STEP_CASE.model, STEP_CASE.time_step
    c = 2 * p.h2
    times = {
        "piperobot step_loop": [],
        "piperobot simulate": [],
        "plain loop": [],
        "inline loop": [],
    }
    n_steps = None
    for _ in range(repeats):
        dt, result = timed(step_loop, STEP_CASE)
        times["piperobot step_loop"].append(dt)
        n_steps = len(result[0]) - 1
        times["piperobot simulate"].append(timed(simulate, STEP_CASE)[0])
        times["plain loop"].append(timed(plain_loop, N_STEPS, T, c, p.f, p.omega)[0])
        times["inline loop"].append(timed(inline_loop, N_STEPS, T, c, p.f, p.omega)[0])
    medians = {name: statistics.median(values) for name, values in times.items()}
    print(f"## Newmark stepping, improved method, {n_steps} steps (median of {repeats})")
    print(f"{'variant':24s} {'median s':>9s} {'steps/s':>12s} {'vs plain loop':>14s}")
    for name, median in medians.items():
        steps = n_steps if name.startswith("piperobot") else N_STEPS
        ratio = (steps / median) / (N_STEPS / medians["plain loop"])
        print(f"{name:24s} {median:9.3f} {steps / median:12.0f} {ratio:13.2f}x")
    # time per step (the extra steps of the crossings do not count against
    # step_loop), paired within each round so a slow moment hits both sides
    per_round = [
        (ours / n_steps) / (inline / N_STEPS)
        for ours, inline in zip(times["piperobot step_loop"], times["inline loop"], strict=True)
    ]
    print(
        f"step_loop time per step / inline loop: median {statistics.median(per_round):.2f}, "
        f"range {min(per_round):.2f}-{max(per_round):.2f} (target <= 1.3)"
    )


def bench_exact(repeats: int) -> None:
    p = ModelParams()
    t_end = 200 * p.period
    t_eval = np.linspace(0.0, t_end, 20_001)
    ours, theirs = [], []
    for _ in range(repeats):
        dt, solution = timed(solve_exact, p, t_end)
        ours.append(dt)
        dt, (switches, x_ref, v_ref) = timed(solve_ivp_reference, p, t_end, t_eval, 1e-12, 1e-14)
        theirs.append(dt)
    x, v, _ = solution(t_eval)
    ours_median, theirs_median = statistics.median(ours), statistics.median(theirs)
    print(f"\n## Exact solution over 200 periods (median of {repeats})")
    print(f"piperobot solve_exact      {ours_median:9.4f} s")
    print(f"solve_ivp DOP853 + events  {theirs_median:9.4f} s")
    print(f"speed-up                   {theirs_median / ours_median:9.1f}x")
    print(f"switches                   {len(solution.switch_times)} vs {len(switches)}")
    print(f"max |switch time diff|     {np.max(np.abs(solution.switch_times - switches)):.2e}")
    print(f"max |x diff| (x up to {np.max(np.abs(x_ref)):.0f})  {np.max(np.abs(x - x_ref)):.2e}")
    print(f"max |x diff| / max |x|     {np.max(np.abs(x - x_ref)) / np.max(np.abs(x_ref)):.2e}")
    print(f"max |v diff|               {np.max(np.abs(v - v_ref)):.2e}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=9)
    args = parser.parse_args()
    bench_stepping(args.repeats)
    bench_exact(args.repeats)


if __name__ == "__main__":
    main()
