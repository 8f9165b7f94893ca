"""Speed of the batch solver and of the design map, measured side by side in one run.

1. Batch stepping in drift-only mode: 10^4 cases x about 10^3 steps (random
   admissible models, 40-100 steps per period, both methods, durations
   that are not whole periods), against a plain numpy loop of the same
   step written out below (fed the cases in the given order and sorted as
   the batch sorts them), and against the single-case loop per case-step.
2. The exact part of the default design map (omega = linspace(0.1, 5, 60)
   x h_ratio in [0.05, 0.1, 0.2, 0.5], h1 = f = 1, 100 periods: steady drift
   and last-period drift at every point, by exact_drifts_batch as the map
   computes them), against scipy's solve_ivp with events
   (tests/reference_ivp.py) on every ``--ivp-stride``-th omega, with their
   agreement.
3. The numerical part of the design map: the 240 points x steps per period
   [40, 80] x both methods, 100 periods, drift-only mode.
4. The exact part of a 500-point design chunk (125 omegas in [0.1, 5] x the
   4 h_ratios, 100 periods), today's single-point path (``exact_drifts``
   point by point) against ``exact_drifts_batch``, with the chunk's
   numerical part beside them (its 2000 cases in drift-only mode), on the
   linear omega grid of ``design_points`` and on a logarithmic one.

Every timing is the median of ``--repeats`` rounds; the candidates of a
part alternate within each round, so a slow moment of the machine (it is
shared) hits all of them.

    python benchmarks/bench_batch.py [--repeats 5] [--ivp-stride 20] [--parts 1234]
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
from reference_ivp import solve_ivp_reference  # noqa: E402

from piperobot.config import Case, ModelParams  # noqa: E402
from piperobot.numerics.batch import drift_last_period_batch, simulate_batch  # noqa: E402
from piperobot.numerics.methods import initial_acceleration, simulate, step_loop  # noqa: E402
from piperobot.numerics.steady import (  # noqa: E402
    drift_steady_exact,
    exact_drifts,
    exact_drifts_batch,
)
from piperobot.numerics.stepping import MERGE_FRACTION  # noqa: E402

N_CASES = 10_000
STEPS = 1_000
SAVED_CASES = 1_000  # save-all mode keeps every sample: a tenth of the cases
DESIGN_OMEGA = np.linspace(0.1, 5.0, 60)
DESIGN_H_RATIO = [0.05, 0.1, 0.2, 0.5]
DESIGN_PERIODS = 100
CHUNK_OMEGAS = 125  # x 4 h_ratios: a 500-point chunk
# as in bench_core: tight enough that solve_ivp agrees with the closed form
# to about 1e-11 over 100 periods
IVP_RTOL, IVP_ATOL = 1e-12, 1e-14


def random_cases(n: int, seed: int = 1) -> list[Case]:
    """Admissible cases of about STEPS steps each."""
    rng = np.random.default_rng(seed)
    cases = []
    for _ in range(n):
        steps_per_period = int(rng.integers(40, 101))
        h1 = float(rng.uniform(0.2, 1.5))
        model = ModelParams(
            omega=float(rng.uniform(0.2, 5.0)),
            f=float(rng.uniform(-1.5, 1.5)),
            h1=h1,
            h2=float(h1 * rng.uniform(0.0, 1.0)),
            x0=float(rng.normal()),
            v0=float(rng.choice([0.0, rng.normal()])),
        )
        method = "improved" if rng.random() < 0.5 else "conventional"
        periods = STEPS / steps_per_period
        cases.append(
            Case(model=model, steps_per_period=steps_per_period, method=method, periods=periods)
        )
    return cases


def plain_numpy_drift(cases: list[Case]) -> tuple[np.ndarray, int]:
    """Reference: the batch written plainly, every rule a full-array np.where.

    Returns the drifts and the number of case-steps taken.
    """
    models = [c.model for c in cases]
    T = np.array([c.time_step for c in cases])
    t_end = np.array([c.t_end for c in cases])
    last_full_start = t_end - T - MERGE_FRACTION * T
    f = np.array([p.f for p in models])
    omega = np.array([p.omega for p in models])
    c_forward = np.array([2 * p.h2 for p in models])
    c_backward = np.array([2 * p.h1 for p in models])
    improved = np.array([c.method == "improved" for c in cases])
    t_query = t_end - 2 * np.pi / omega
    t = np.zeros(len(cases))
    x = np.array([p.x0 for p in models])
    v = np.array([p.v0 for p in models])
    a = np.array([initial_acceleration(p) for p in models])
    case = np.arange(len(cases))
    x_end, x_back = np.full(len(cases), np.nan), np.full(len(cases), np.nan)
    pending = t_query >= 0
    case_steps = 0
    while case.size:
        case_steps += case.size
        c = np.where((v > 0) | ((v == 0) & (a > 0)), c_forward, c_backward)
        final = t > last_full_start
        s = np.where(final, t_end - t, T)
        t1 = t + s
        a1 = (f * np.sin(omega * t1) - c * (v + 0.5 * s * a)) / (1 + 0.5 * s * c)
        v1 = v + s * (0.5 * a + 0.5 * a1)
        x1 = x + s * v + s * s * (0.25 * a + 0.25 * a1)
        crossed = improved & (((v < 0) & (v1 > 0)) | ((v > 0) & (v1 < 0)))
        with np.errstate(divide="ignore", invalid="ignore"):
            Tr = np.where(crossed, -v / (v1 - v) * s, s)
        t1 = np.where(crossed, t + Tr, np.where(final, t_end, t1))
        x1 = np.where(crossed, x + (x1 - x) * Tr / s, x1)
        a1 = np.where(crossed, a + (a1 - a) * Tr / s, a1)
        v1 = np.where(crossed, 0.0, v1)
        passed = pending & (t1 > t_query)
        if passed.any():
            h = t1[passed] - t[passed]
            u = (t_query[passed] - t[passed]) / h
            w = 1.0 - u
            x_back[case[passed]] = (
                (1 + 2 * u) * (w * w) * x[passed]
                + u * (w * w) * h * v[passed]
                + u * u * (3 - 2 * u) * x1[passed]
                + u * u * (u - 1) * h * v1[passed]
            )
            pending = pending & ~passed
        t, x, v, a = t1, x1, v1, a1
        done = t >= t_end
        if done.any():
            x_end[case[done]] = x[done]
            keep = ~done
            t, x, v, a, case, pending = (
                t[keep],
                x[keep],
                v[keep],
                a[keep],
                case[keep],
                pending[keep],
            )
            T, t_end, last_full_start, f, omega = (
                T[keep],
                t_end[keep],
                last_full_start[keep],
                f[keep],
                omega[keep],
            )
            c_forward, c_backward, improved, t_query = (
                c_forward[keep],
                c_backward[keep],
                improved[keep],
                t_query[keep],
            )
    return x_end - x_back, case_steps


def phase_order(cases: list[Case]) -> np.ndarray:
    """The order the batch solver runs the cases in (phase step, then method)."""
    return np.lexsort(
        (
            [c.method == "improved" for c in cases],
            [c.model.omega * c.time_step for c in cases],
        )
    )


def timed(fn, *args) -> tuple[float, object]:
    start = time.perf_counter()
    result = fn(*args)
    return time.perf_counter() - start, result


def bench_stepping(repeats: int) -> None:
    cases = random_cases(N_CASES)
    order = phase_order(cases)
    sorted_cases = [cases[i] for i in order]
    single_sample = cases[:: N_CASES // 50]
    single_case_steps = sum(len(step_loop(c).t) - 1 for c in single_sample)
    saved = cases[:: N_CASES // SAVED_CASES]
    candidates = {
        "batch (drift mode)": lambda: drift_last_period_batch(cases),
        "plain numpy loop": lambda: plain_numpy_drift(cases),
        "plain numpy, sorted": lambda: plain_numpy_drift(sorted_cases),
        f"simulate_batch, {SAVED_CASES}": lambda: simulate_batch(saved),
        f"simulate loop, {SAVED_CASES}": lambda: [simulate(c) for c in saved],
    }
    times = {name: [] for name in [*candidates, "single-case step_loop"]}
    results = {}
    for _ in range(repeats):
        for name, run in candidates.items():
            dt, results[name] = timed(run)
            times[name].append(dt)
        times["single-case step_loop"].append(
            timed(lambda: [step_loop(c) for c in single_sample])[0]
        )
    drift = results["batch (drift mode)"]
    (plain, case_steps), (plain_sorted, _) = (
        results["plain numpy loop"],
        results["plain numpy, sorted"],
    )
    agree = np.max(np.abs(drift - plain) / np.abs(plain))
    agree_sorted = np.max(np.abs(drift[order] - plain_sorted) / np.abs(plain_sorted))
    medians = {name: statistics.median(values) for name, values in times.items()}
    rates = {name: case_steps / median for name, median in medians.items()}
    rates["single-case step_loop"] = single_case_steps / medians["single-case step_loop"]
    saved_steps = sum(len(frame) - 1 for frame in results[f"simulate_batch, {SAVED_CASES}"])
    for name in (f"simulate_batch, {SAVED_CASES}", f"simulate loop, {SAVED_CASES}"):
        rates[name] = saved_steps / medians[name]
    print(
        f"## Batch stepping, {N_CASES} cases x ~{case_steps / N_CASES:.0f} steps "
        f"(median of {repeats})"
    )
    print(f"{'variant':24s} {'median s':>9s} {'case-steps/s':>13s} {'vs batch':>9s}")
    for name, median in medians.items():
        print(
            f"{name:24s} {median:9.3f} {rates[name]:13.3g} "
            f"{rates[name] / rates['batch (drift mode)']:8.2f}x"
        )
    per_round = [
        p / b for b, p in zip(times["batch (drift mode)"], times["plain numpy loop"], strict=True)
    ]
    print(
        f"plain numpy loop time / batch time: median {statistics.median(per_round):.2f} "
        f"(paired per round); target batch >= 3.5e7 case-steps/s"
    )
    print(f"batch vs plain loop drifts: max rel diff {agree:.1e}; sorted input {agree_sorted:.1e}")


def design_points() -> list[ModelParams]:
    return [
        ModelParams(omega=float(w), f=1.0, h1=1.0, h2=r * 1.0)
        for r in DESIGN_H_RATIO
        for w in DESIGN_OMEGA
    ]


def exact_design_map(points: list[ModelParams]) -> np.ndarray:
    return np.column_stack(exact_drifts_batch(points, DESIGN_PERIODS))


def exact_single_point(points: list[ModelParams]) -> np.ndarray:
    """Today's path: exact_drifts one point at a time."""
    return np.array([exact_drifts(p, DESIGN_PERIODS) for p in points])


def ivp_last_period(points: list[ModelParams]) -> np.ndarray:
    drifts = []
    for p in points:
        t_end = DESIGN_PERIODS * p.period
        window = np.array([t_end - p.period, t_end])
        _, x, _ = solve_ivp_reference(p, t_end, window, IVP_RTOL, IVP_ATOL)
        drifts.append(x[1] - x[0])
    return np.array(drifts)


def numerical_design_map(points: list[ModelParams]) -> np.ndarray:
    cases = [
        Case(model=p, steps_per_period=n, method=m, periods=DESIGN_PERIODS)
        for p in points
        for n in (40, 80)
        for m in ("conventional", "improved")
    ]
    return drift_last_period_batch(cases)


def bench_design(repeats: int, ivp_stride: int) -> None:
    points = design_points()
    subset = [p for i, p in enumerate(points) if i % len(DESIGN_OMEGA) % ivp_stride == 0]
    times = {"exact map": [], "numerical map": [], "exact subset": [], "solve_ivp subset": []}
    for _ in range(repeats):
        dt, exact = timed(exact_design_map, points)
        times["exact map"].append(dt)
        times["numerical map"].append(timed(numerical_design_map, points)[0])
        dt, exact_subset = timed(exact_design_map, subset)
        times["exact subset"].append(dt)
        dt, ivp = timed(ivp_last_period, subset)
        times["solve_ivp subset"].append(dt)
    m = {name: statistics.median(values) for name, values in times.items()}
    last_diff = np.max(np.abs(exact_subset[:, 0] - ivp) / np.abs(exact_subset[:, 0]))
    # the map reads the steady drift off the settled iterates where it can;
    # the bracketed Newton search must find the same orbit
    newton = np.array([drift_steady_exact(p) for p in subset])
    steady_diff = np.max(np.abs(newton - exact_subset[:, 1]) / np.abs(newton))
    settled_diff = np.max(np.abs(exact[:, 1] - exact[:, 0]) / np.abs(exact[:, 1]))
    print(f"\n## Design map, {len(points)} points, {DESIGN_PERIODS} periods (median of {repeats})")
    print(f"exact part (steady + last-period drift)  {m['exact map']:7.3f} s")
    print(f"numerical part ({4 * len(points)} cases, drift mode)   {m['numerical map']:7.3f} s")
    total = m["exact map"] + m["numerical map"]
    print(f"both parts                               {total:7.3f} s   (goal < 3 s)")
    per_ours = m["exact subset"] / len(subset)
    per_ivp = m["solve_ivp subset"] / len(subset)
    print(
        f"exact, on {len(subset)} of the points: {per_ours * 1e3:.2f} ms/point; solve_ivp "
        f"(DOP853, events, rtol {IVP_RTOL:g}, last-period drift only) "
        f"{per_ivp * 1e3:.0f} ms/point: "
        f"{per_ivp / per_ours:.0f}x; the whole map would take solve_ivp "
        f"~{per_ivp * len(points):.0f} s"
    )
    print(f"last-period drift, exact vs solve_ivp: max rel diff {last_diff:.1e}")
    print(f"steady drift, Newton search vs the map's: max rel diff {steady_diff:.1e}")
    print(f"steady vs last-period exact drift over the map: max rel diff {settled_diff:.1e}")


def chunk_points(omegas: np.ndarray) -> list[ModelParams]:
    """A design chunk: the default model at every (omega, h_ratio), omega outer."""
    return [
        ModelParams(omega=float(w), f=1.0, h1=1.0, h2=r * 1.0)
        for w in omegas
        for r in DESIGN_H_RATIO
    ]


def bench_exact_chunk(repeats: int) -> None:
    grids = {
        "linear": np.linspace(0.1, 5.0, CHUNK_OMEGAS),
        "log": np.geomspace(0.1, 5.0, CHUNK_OMEGAS),
    }
    for spacing, omegas in grids.items():
        points = chunk_points(omegas)
        candidates = {
            "single-point exact_drifts": lambda points=points: exact_single_point(points),
            "exact_drifts_batch": lambda points=points: exact_design_map(points),
            f"numerical, {4 * len(points)} cases": lambda points=points: numerical_design_map(
                points
            ),
        }
        times = {name: [] for name in candidates}
        results = {}
        for _ in range(repeats):
            for name, run in candidates.items():
                dt, results[name] = timed(run)
                times[name].append(dt)
        single, batch = results["single-point exact_drifts"], results["exact_drifts_batch"]
        diff = np.abs(batch - single) / np.abs(single)
        m = {name: statistics.median(values) for name, values in times.items()}
        paired = statistics.median(
            a / b
            for a, b in zip(
                times["single-point exact_drifts"], times["exact_drifts_batch"], strict=True
            )
        )
        numerical = m[f"numerical, {4 * len(points)} cases"]
        print(
            f"\n## Exact part of a {len(points)}-point chunk, {spacing} omega in [0.1, 5] "
            f"x h_ratio {DESIGN_H_RATIO}, {DESIGN_PERIODS} periods (median of {repeats}, "
            "interleaved)"
        )
        print(f"{'variant':28s} {'median s':>9s} {'vs batch':>9s} {'vs numerical':>13s}")
        for name, median in m.items():
            print(
                f"{name:28s} {median:9.3f} {median / m['exact_drifts_batch']:8.2f}x "
                f"{median / numerical:12.2f}x"
            )
        print(
            f"single-point / batch: {paired:.1f}x paired per round (target >= 20x); "
            f"exact part / numerical part: {m['exact_drifts_batch'] / numerical:.2f} (target < 1)"
        )
        print(
            f"batch vs single-point: max rel diff {np.max(diff[:, 0]):.1e} (last-period drift), "
            f"{np.max(diff[:, 1]):.1e} (steady drift)"
        )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--ivp-stride", type=int, default=20)
    parser.add_argument("--parts", default="1234", help="which parts to run, e.g. 4")
    args = parser.parse_args()
    if "1" in args.parts:
        bench_stepping(args.repeats)
    if "2" in args.parts or "3" in args.parts:
        bench_design(args.repeats, args.ivp_stride)
    if "4" in args.parts:
        bench_exact_chunk(args.repeats)


if __name__ == "__main__":
    main()
