"""Speed of the simulation core, measured side by side in one run.

1. Improved Newmark stepping over 1e6 steps against a plain Python loop of
   the same step (``newmark_step`` called in a loop, four lists appended),
   and against the same loop with the step's arithmetic written inline. The
   ratio of ``step_loop`` to the inline loop is the cost of keeping the
   formula in one function (target: at most 1.3).
2. The exact solution over 200 periods against scipy's ``solve_ivp``
   (DOP853, terminal events at v = 0, rtol 1e-12), with their agreement.
3. One case through the command line, ``piperobot simulate
   --steps-per-period 100000 --periods 10 --method improved`` (10^6 steps to
   a Parquet file), against the plain and the inline loop of part 1 and a
   loop that calls the spec's step as a function of this file
   (``spec_step_loop``) over as many steps, each in a process of its own
   (so that all start with the memory a new process has). The start-up of
   each (the interpreter, the imports, the command's fixed metadata) is
   that of the same process for 10 steps,
   timed in the same round and subtracted. Beside it, where the command's
   time goes, from its parts run in this process.

Every timing is the median of ``--repeats`` runs; the candidates alternate
within each round so that a slow moment of the machine hits all of them.

    python benchmarks/bench_core.py [--repeats 9] [--parts 123]
"""

from __future__ import annotations

import argparse
import inspect
import math
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
from reference_ivp import solve_ivp_reference  # noqa: E402

from piperobot.config import Case, ModelParams  # noqa: E402
from piperobot.io import SCHEMA, content_digest, write_samples  # noqa: E402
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


def spec_step(x0: float, v0: float, a0: float, s: float, c: float, force1: float) -> tuple:
    """The Newmark step as spec section 2 writes it (beta = 1/4, gamma = 1/2), in a function.

    Kept here, apart from the package, so that part 3's reference does not
    move when the package's step does.
    """
    a1 = (force1 - c * (v0 + 0.5 * s * a0)) / (1.0 + 0.5 * s * c)
    v1 = v0 + s * (0.5 * a0 + 0.5 * a1)
    x1 = x0 + s * v0 + s * s * (0.25 * a0 + 0.25 * a1)
    return x1, v1, a1


def spec_step_loop(n: int, T: float, c: float, f: float, omega: float) -> list:
    """Reference: spec_step called n times, results kept in lists."""
    t = x = v = a = 0.0
    ts, xs, vs, as_ = [t], [x], [v], [a]
    sin = math.sin
    for _ in range(n):
        t = t + T
        x, v, a = spec_step(x, v, a, T, c, f * sin(omega * t))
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
        n_steps = len(result.t) - 1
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


#: The command of part 3, and the same for a run of 10 steps (its start-up).
CLI = [str(Path(sys.executable).with_name("piperobot")), "simulate", "--method", "improved"]
CLI_RUN = ["--steps-per-period", "100000", "--periods", "10"]
CLI_STARTUP = ["--steps-per-period", "10", "--periods", "1"]


def run_command(args: list[str]) -> float:
    start = time.perf_counter()
    subprocess.run([*CLI, *args], check=True, capture_output=True)
    return time.perf_counter() - start


def command_parts(out: Path) -> dict[str, float]:
    """Time the parts of the command's work on the case of part 3, in this process."""
    import pyarrow as pa

    parts = {}
    start = time.perf_counter()
    samples = simulate(STEP_CASE)
    parts["simulate (loop, arrays, check, frame)"] = time.perf_counter() - start
    start = time.perf_counter()
    record = step_loop(STEP_CASE)
    parts["  of which step_loop"] = time.perf_counter() - start
    del record
    start = time.perf_counter()
    pa.Table.from_pandas(samples, schema=SCHEMA, preserve_index=False)
    parts["  Arrow table from the frame"] = time.perf_counter() - start
    start = time.perf_counter()
    content_digest(samples)
    parts["  content digest (SHA-256)"] = time.perf_counter() - start
    start = time.perf_counter()
    write_samples(samples, STEP_CASE, os.devnull)  # written through, to no file
    encoding = time.perf_counter() - start
    parts["Parquet bytes (table, digest, write)"] = encoding
    start = time.perf_counter()
    write_samples(samples, STEP_CASE, out)
    parts["write the file (the same into a file, less the above)"] = (
        time.perf_counter() - start - encoding
    )
    return parts


def run_loop(loop, steps: int) -> float:
    """Time ``loop`` (inline_loop or plain_loop) over ``steps`` steps in a process of its own."""
    p = STEP_CASE.model
    code = "\n".join(
        [
            "import math",
            "from piperobot.numerics.integrators import newmark_step",
            inspect.getsource(spec_step),
            inspect.getsource(loop),
            f"{loop.__name__}({steps}, {STEP_CASE.time_step!r}, {2 * p.h2!r}, {p.f!r}, "
            f"{p.omega!r})",
        ]
    )
    start = time.perf_counter()
    subprocess.run([sys.executable, "-c", code], check=True)
    return time.perf_counter() - start


def bench_command(repeats: int) -> None:
    runs = {
        "piperobot simulate": lambda steps, out: run_command(
            [*(CLI_RUN if steps == N_STEPS else CLI_STARTUP), "--out", out]
        ),
        "inline loop": lambda steps, out: run_loop(inline_loop, steps),
        "spec_step loop": lambda steps, out: run_loop(spec_step_loop, steps),
        "plain loop (newmark_step)": lambda steps, out: run_loop(plain_loop, steps),
    }
    times: dict[tuple[str, int], list[float]] = {
        (name, steps): [] for name in runs for steps in (N_STEPS, 10)
    }
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "case.parquet")
        for _ in range(repeats):
            for (name, steps), values in times.items():
                values.append(runs[name](steps, out))
        parts = command_parts(Path(tmp) / "parts.parquet")
    m = {key: statistics.median(values) for key, values in times.items()}
    work = {name: m[name, N_STEPS] - m[name, 10] for name in runs}
    print(
        f"\n## piperobot simulate {' '.join(CLI_RUN)} --method improved ({N_STEPS} steps) "
        f"against plain loops, each a new process (median of {repeats}, interleaved)"
    )
    print(f"{'':28s} {'10^6 steps':>10s} {'10 steps':>9s} {'difference':>11s}")
    for name in runs:
        print(f"{name:28s} {m[name, N_STEPS]:9.3f}s {m[name, 10]:8.3f}s {work[name]:10.3f}s")

    def paired(reference: str) -> list[float]:
        return [
            (c - cs) / (r - rs)
            for c, cs, r, rs in zip(
                times["piperobot simulate", N_STEPS],
                times["piperobot simulate", 10],
                times[reference, N_STEPS],
                times[reference, 10],
                strict=True,
            )
        ]

    for reference in ("inline loop", "spec_step loop", "plain loop (newmark_step)"):
        ratios = paired(reference)
        print(
            f"command / {reference}, start-up subtracted: "
            f"{work['piperobot simulate'] / work[reference]:.2f} (medians); paired per round "
            f"median {statistics.median(ratios):.2f}, range {min(ratios):.2f}-{max(ratios):.2f}"
        )
    print(
        "target: command / plain loop <= 1.2 (the plain loop calls the package's newmark_step; "
        "the spec_step loop calls this file's copy of the spec's step, which does not change "
        "with the package)"
    )
    print("where the command's time goes (each part once, in this process):")
    for name, seconds in parts.items():
        print(f"  {name:40s} {seconds:7.3f} s")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=9)
    parser.add_argument("--parts", default="123", help="which parts to run, e.g. 3")
    args = parser.parse_args()
    if "1" in args.parts:
        bench_stepping(args.repeats)
    if "2" in args.parts:
        bench_exact(args.repeats)
    if "3" in args.parts:
        bench_command(args.repeats)


if __name__ == "__main__":
    main()
