"""CPU time to reach a displacement error: Newmark against scipy's solve_ivp, side by side.

For each target of max |x - x_exact| (1e-3 and 1e-6) and each series of the
work-precision study (spec section 11: conventional and improved Newmark,
the improved method through the batch solver at 10^4 cases, RK45, DOP853,
LSODA and Radau with and without events), the cheapest setting whose error
is at or below the target, on ladders twice as fine as the study's (steps
per period 20 * 2^(k/2) up to 40960, rtol 10^(-k/2) from 1e-3 to 1e-10).
"Cheapest" is the least median CPU time (``time.process_time``) among the
three qualifying settings with the fewest right-hand-side calls. The repeats
are interleaved: each round runs every candidate once, so a slow moment of
the machine hits all of them. Times are reported as ratios to the improved
Newmark at the same target; a batch row's time is per case.

A batch row's error is that of the single improved run at the same step
(the batch solver reproduces its samples, tests/test_batch.py), and the
batch runs only up to 1280 steps per period (12,800 steps of 10^4 cases take
about 3 s a run), so it reaches 1e-3 but not 1e-6.

    python benchmarks/bench_workprecision.py [--repeats 3]
"""

from __future__ import annotations

import argparse
import math
from dataclasses import replace

import pandas as pd
import scipy

from piperobot.config import ModelParams, WorkPrecisionStudy
from piperobot.studies.workprecision import (
    cpu_name,
    time_settings,
    workprecision_cost,
    workprecision_settings,
)

TARGETS = (1e-3, 1e-6)
BATCH_CASES = 10_000
BATCH_MAX_STEPS = 1280
CANDIDATES = 3
MODEL = ModelParams()
STUDY = WorkPrecisionStudy(
    steps_per_period=sorted({round(20 * 2 ** (k / 2)) for k in range(23)}),
    rtol=[10 ** (-k / 2) for k in range(6, 21)],
    batch_cases=0,  # the batch rows are added from the improved ones below
)
BASELINE = "improved Newmark"


def settings_table() -> tuple[pd.DataFrame, list]:
    """Every setting with its error and counts, the batch rows included."""
    settings = workprecision_settings(STUDY)
    cost = workprecision_cost(STUDY, MODEL)
    improved = cost["label"] == BASELINE
    batch = cost[improved & (cost["steps_per_period"] <= BATCH_MAX_STEPS)].copy()
    batch["label"] = f"improved Newmark, batch of {BATCH_CASES}"
    batch["integrator"] = "newmark-batch"
    for index in batch.index:
        settings.append(
            replace(
                settings[index],
                label=batch.at[index, "label"],
                integrator="newmark-batch",
                batch_cases=BATCH_CASES,
            )
        )
    batch["batch_cases"] = BATCH_CASES
    table = pd.concat([cost, batch], ignore_index=True)
    return table, settings


def candidates(table: pd.DataFrame) -> dict[tuple[str, float], list[int]]:
    """Rows to time for each (series, target): the qualifying ones with fewest calls."""
    chosen = {}
    for label, rows in table.groupby("label", sort=False):
        for target in TARGETS:
            good = rows[rows["max_abs_x_error"] <= target].sort_values("rhs_calls")
            chosen[label, target] = good.index[:CANDIDATES].tolist()
    return chosen


def setting_name(row: pd.Series) -> str:
    if math.isnan(row["rtol"]):
        return f"N = {row['steps_per_period']:.0f}"
    return f"rtol = {row['rtol']:.1e}"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()

    table, settings = settings_table()
    chosen = candidates(table)
    timed = sorted({i for rows in chosen.values() for i in rows})
    medians = time_settings([settings[i] for i in timed], MODEL, STUDY.periods, args.repeats)
    per_case = {
        i: seconds / table.at[i, "batch_cases"] for i, seconds in zip(timed, medians, strict=True)
    }

    print(
        f"# Work-precision, paper model, {STUDY.periods:g} periods: CPU time to reach "
        f"max |x error| (median of {args.repeats}, interleaved)"
    )
    print(f"# CPU: {cpu_name()}; scipy {scipy.__version__}; batch times per case")
    for target in TARGETS:
        best = {
            label: min(rows, key=per_case.__getitem__)
            for (label, t), rows in chosen.items()
            if t == target and rows
        }
        baseline = per_case[best[BASELINE]] if BASELINE in best else math.nan
        print(f"\n## max |x error| <= {target:.0e}")
        header = f"{'series':34s} {'setting':16s} {'error':>8s} {'rhs calls':>10s}"
        print(f"{header} {'event calls':>11s} {'CPU ms':>9s} {'/ improved':>10s}")
        for label in dict.fromkeys(table["label"]):
            if label not in best:
                print(f"{label:34s} {'not reached':16s}")
                continue
            row = table.loc[best[label]]
            ms = 1e3 * per_case[best[label]]
            print(
                f"{label:34s} {setting_name(row):16s} {row['max_abs_x_error']:8.1e} "
                f"{row['rhs_calls']:10d} {row['n_event_calls']:11d} {ms:9.3f} "
                f"{per_case[best[label]] / baseline:10.2f}"
            )


if __name__ == "__main__":
    main()
