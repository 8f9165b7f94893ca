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
from piperobot.numerics.model import forward_phase  # noqa: E402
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


class CountingNumpy:
    """Stands in for numpy in :func:`numpy_floor_step` and counts the calls made through it."""

    def __init__(self) -> None:
        self.calls: dict[str, int] = {}

    def __getattr__(self, name: str):
        function = getattr(np, name)

        def counted(*args, **kwargs):
            self.calls[name] = self.calls.get(name, 0) + 1
            return function(*args, **kwargs)

        return counted


def numpy_floor_step(xp, state: dict[str, np.ndarray]) -> None:
    """One step of the numpy floor, in place: spec section 2's update and nothing else.

    t1 = t0 + T, the forcing f sin(w t1), and a1, v1, x1 by the spec's
    formulas with beta = 1/4, gamma = 1/2, every operation a ufunc call
    into a buffer; the factors (1 - gamma) T and 1 + gamma T c are computed
    once, outside the loop. No coefficient law (c stays the first step's),
    no reduced step, no last step, no bookkeeping. ``xp`` is numpy, or a
    :class:`CountingNumpy` to count the calls.
    """
    t, x, v, a, a1 = state["t"], state["x"], state["v"], state["a"], state["a1"]
    T, c, f, omega = state["T"], state["c"], state["f"], state["omega"]
    predictor, denominator, T_squared = state["predictor"], state["denominator"], state["T2"]
    force, work, other = state["force"], state["work"], state["other"]
    xp.add(t, T, out=t)  # t1 = t0 + T
    xp.multiply(omega, t, out=force)
    xp.sin(force, out=force)
    xp.multiply(f, force, out=force)  # f sin(w t1)
    # a1 = (f sin(w t1) - c (v0 + (1 - gamma) T a0)) / (1 + gamma T c)
    xp.multiply(predictor, a, out=work)
    xp.add(v, work, out=work)
    xp.multiply(c, work, out=work)
    xp.subtract(force, work, out=a1)
    xp.divide(a1, denominator, out=a1)
    # x1 = x0 + T v0 + T^2 ((1/2 - beta) a0 + beta a1), before v0 is overwritten
    xp.multiply(T, v, out=work)
    xp.add(x, work, out=x)
    xp.multiply(0.25, a, out=work)
    xp.multiply(0.25, a1, out=other)
    xp.add(work, other, out=work)
    xp.multiply(T_squared, work, out=work)
    xp.add(x, work, out=x)
    # v1 = v0 + T ((1 - gamma) a0 + gamma a1)
    xp.multiply(0.5, a, out=work)
    xp.multiply(0.5, a1, out=other)
    xp.add(work, other, out=work)
    xp.multiply(T, work, out=work)
    xp.add(v, work, out=v)
    state["a"], state["a1"] = a1, a  # a1 is the next step's a0


def floor_state(cases: list[Case]) -> dict[str, np.ndarray]:
    """The numpy floor's arrays for ``cases``, in the order given."""
    models = [c.model for c in cases]
    T = np.array([c.time_step for c in cases])
    v = np.array([p.v0 for p in models])
    a = np.array([initial_acceleration(p) for p in models])
    # the first step's coefficient by law (4), kept for the whole run
    c = np.where(forward_phase(v, a), [2.0 * p.h2 for p in models], [2.0 * p.h1 for p in models])
    n = len(cases)
    return {
        "t": np.zeros(n),
        "x": np.array([p.x0 for p in models]),
        "v": v,
        "a": a,
        "a1": np.empty(n),
        "T": T,
        "c": c,
        "f": np.array([p.f for p in models]),
        "omega": np.array([p.omega for p in models]),
        "predictor": 0.5 * T,
        "denominator": 1.0 + 0.5 * T * c,
        "T2": T * T,
        "force": np.empty(n),
        "work": np.empty(n),
        "other": np.empty(n),
    }


def numpy_floor(start: dict[str, np.ndarray], steps: int) -> int:
    """Run the numpy floor for ``steps`` steps from ``start`` (a :func:`floor_state`).

    The state is copied first (a few microseconds); building it from the
    cases is left out of the floor, while the batch's timing includes its
    own start. Returns the case-steps taken.
    """
    state = {name: values.copy() for name, values in start.items()}
    for _ in range(steps):
        numpy_floor_step(np, state)
    return steps * len(state["t"])


def floor_operations() -> dict[str, int]:
    """The numpy calls of one step of the floor, by function, counted on a real step."""
    counting = CountingNumpy()
    numpy_floor_step(counting, floor_state(random_cases(3)))
    return counting.calls


def numba_drift_kernel():
    """The drift-only batch as a numba kernel, a case at a time, or None without numba.

    A measurement, not a second solver: law (4), the Newmark factors, the
    reduced step and the Hermite step are the package's own functions
    compiled by numba; the Newmark update is written out here in the
    package's 12 operations. Its drifts are compared with the batch solver's.
    """
    try:
        import numba
    except ImportError:
        return None
    from piperobot.numerics.integrators import newmark_factors, reduced_step
    from piperobot.numerics.interpolation import hermite_interpolate

    law = numba.njit(forward_phase)
    factors = numba.njit(newmark_factors)
    reduce = numba.njit(reduced_step)
    hermite = numba.njit(hermite_interpolate)

    @numba.njit(cache=False)
    def drifts(T, t_end, last_start, t_query, f, omega, c_fw, c_bw, improved, x0, v0, a0):
        out = np.empty(T.size)
        for i in range(T.size):
            t, x, v, a, anchor, k, back = 0.0, x0[i], v0[i], a0[i], 0.0, 0.0, np.nan
            query = t_query[i] if t_query[i] >= 0.0 else np.inf
            while t < t_end[i]:
                c = c_fw[i] if law(v, a) else c_bw[i]
                final = t > last_start[i]
                if final:
                    s = t_end[i] - t
                    t1 = t + s
                else:
                    s = T[i]
                    t1 = anchor + (k + 1.0) * s
                predictor, denominator, beta_s2 = factors(s, c)
                a1 = (f[i] * np.sin(omega[i] * t1) - c * (v + predictor * a)) / denominator
                both = a + a1
                v1 = v + predictor * both
                x1 = x + s * v + beta_s2 * both
                if improved[i] and ((v < 0.0 < v1) or (v > 0.0 > v1)):
                    t1, x1, v1, a1 = reduce(t, x, v, a, s, x1, v1, a1)
                    anchor, k = t1, 0.0
                elif final:
                    t1 = t_end[i]
                else:
                    k += 1.0
                if t1 > query:
                    back = hermite(t, x, v, t1, x1, v1, query)
                    query = np.inf
                t, x, v, a = t1, x1, v1, a1
            out[i] = x - back
        return out

    return drifts


def numba_inputs(cases: list[Case]) -> tuple[np.ndarray, ...]:
    models = [c.model for c in cases]
    T = np.array([c.time_step for c in cases])
    t_end = np.array([c.t_end for c in cases])
    return (
        T,
        t_end,
        t_end - T - MERGE_FRACTION * T,
        np.array([c.t_end - p.period for c, p in zip(cases, models, strict=True)]),
        np.array([p.f for p in models]),
        np.array([p.omega for p in models]),
        np.array([2.0 * p.h2 for p in models]),
        np.array([2.0 * p.h1 for p in models]),
        np.array([c.method == "improved" for c in cases]),
        np.array([p.x0 for p in models]),
        np.array([p.v0 for p in models]),
        np.array([initial_acceleration(p) for p in models]),
    )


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
    _, batch_case_steps = plain_numpy_drift(cases)
    floor_steps = round(batch_case_steps / N_CASES)
    floor_start = floor_state(sorted_cases)
    candidates = {
        "batch (drift mode)": lambda: drift_last_period_batch(cases),
        "numpy floor": lambda: numpy_floor(floor_start, floor_steps),
        "plain numpy loop": lambda: plain_numpy_drift(cases),
        "plain numpy, sorted": lambda: plain_numpy_drift(sorted_cases),
        f"simulate_batch, {SAVED_CASES}": lambda: simulate_batch(saved),
        f"simulate loop, {SAVED_CASES}": lambda: [simulate(c) for c in saved],
    }
    kernel = numba_drift_kernel()
    if kernel is not None:
        inputs = numba_inputs(cases)
        compile_time = timed(kernel, *inputs)[0]  # the first call compiles
        candidates["numba kernel"] = lambda: kernel(*inputs)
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
    rates["numpy floor"] = floor_steps * N_CASES / medians["numpy floor"]
    if kernel is not None:
        rates["numba kernel"] = case_steps / medians["numba kernel"]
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
    # per case-step, so that the crossings' extra steps do not count against the batch
    floor_ratio = [
        (b / case_steps) / (fl / (floor_steps * N_CASES))
        for b, fl in zip(times["batch (drift mode)"], times["numpy floor"], strict=True)
    ]
    operations = floor_operations()
    arithmetic = sum(n for name, n in operations.items() if name != "sin")
    shown = ", ".join(f"{n} {name}" for name, n in sorted(operations.items()))
    print(
        f"numpy floor: {floor_steps} steps of the {N_CASES} cases in the batch's order, per step "
        f"{operations.get('sin', 0)} np.sin and {arithmetic} arithmetic ufunc calls ({shown}), "
        "all into out= buffers"
    )
    print(
        f"batch time per case-step / numpy floor: median {statistics.median(floor_ratio):.2f}, "
        f"range {min(floor_ratio):.2f}-{max(floor_ratio):.2f} (paired per round; target <= 1.25)"
    )
    print(f"batch vs plain loop drifts: max rel diff {agree:.1e}; sorted input {agree_sorted:.1e}")
    if kernel is None:
        print("numba kernel: numba is not installed (optional; see numba_drift_kernel)")
    else:
        import numba

        same = np.nanmax(np.abs(results["numba kernel"] - drift) / np.abs(drift))
        print(
            f"numba kernel (numba {numba.__version__}): first call (compiling) "
            f"{compile_time:.2f} s; drifts against the batch's: max rel diff {same:.1e}"
        )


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
