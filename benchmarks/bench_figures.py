"""Time every figure of the paper, in both formats, beside the figure code before it.

The reference is the plotting module as it was before the print-quality and
speed work: ``src/piperobot/plotting.py`` of the commit ``--base`` (default
2eec924), checked out with ``git worktree add`` into a temporary folder and
loaded beside today's package, its two imports of modules that have moved
since (``exact`` and ``model``, now in ``numerics``) given their new homes.
Both draw from the same inputs, read from a built ``results`` folder (run
``snakemake -c2`` first), and write PDF and PNG to a scratch folder. Each
round times every figure old, then new, in one process, after a first round
that is not counted (fonts and caches); reported are medians over
``--repeats`` rounds and the ratio old/new of the medians:

    python benchmarks/bench_figures.py [--repeats 5] [--results results] [--base 2eec924]

A case is its three figures (dynamics, phase, force), with the exact
solution and the residuals they show; a study figure includes the data
its job derives from the files it reads.
"""

from __future__ import annotations

import argparse
import importlib
import importlib.util
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from types import ModuleType

import pandas as pd

from piperobot.casedata import case_figure_data, residuals, time_errors
from piperobot.config import PAPER_CASES, PipelineConfig
from piperobot.io import read_samples, read_table
from piperobot.plotting import cases as case_plots
from piperobot.plotting import studies as study_plots
from piperobot.plotting.style import save_figure
from piperobot.studies.convergence import ORDER_METRICS

HERE = Path(__file__).resolve().parents[1]
#: The modules the old figure code imports that have moved since, to where they are now.
MOVED = {
    "piperobot.exact": "piperobot.numerics.exact",
    "piperobot.model": "piperobot.numerics.model",
}

Draw = Callable[[Path], None]


def figure_code_before(base: str, folder: Path) -> ModuleType:
    """Check ``base`` out into ``folder`` and load its plotting module beside today's."""
    subprocess.run(
        ["git", "-C", str(HERE), "worktree", "add", "--detach", str(folder), base],
        check=True,
        capture_output=True,
    )
    for old, new in MOVED.items():
        sys.modules.setdefault(old, importlib.import_module(new))
    path = folder / "src" / "piperobot" / "plotting.py"
    spec = importlib.util.spec_from_file_location("plotting_before", path)
    assert spec is not None and spec.loader is not None, path
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def saved(figures: dict, folder: Path, save) -> None:
    for name, figure in figures.items():
        save(figure, folder / f"{name}.pdf", folder / f"{name}.png")


def tasks(results: Path, before: ModuleType) -> dict[str, tuple[Draw | None, Draw]]:
    """Each figure's (old, new) drawing, by name; old is None for a figure it lacked."""
    save_before = before.save_figure
    cases = PipelineConfig().case_list()
    samples = {i: read_samples(results / "simulations" / f"{i}.parquet")[0] for i in PAPER_CASES}
    runs = {i: (samples[i], cases[i]) for i in PAPER_CASES}
    errors = pd.read_csv(results / "studies" / "convergence" / "errors.csv")
    shown = [m for m in ORDER_METRICS if m[0] not in ("x_end_error", "drift_per_period_error")]
    design, _ = read_table(results / "studies" / "design" / "design.parquet")
    offsets = pd.read_csv(results / "studies" / "design" / "switch-offsets.csv")
    ratios = pd.read_csv(results / "studies" / "sensitivity" / "ratios.csv")
    cost = pd.read_csv(results / "studies" / "workprecision" / "cost.csv")
    found: dict[str, tuple[Draw | None, Draw]] = {}
    for case_id in PAPER_CASES:
        s, case = runs[case_id]
        found[f"case {case_id}"] = (
            lambda out, s=s, case=case: saved(before.case_figures(s, case), out, save_before),
            lambda out, s=s, case=case: saved(
                case_plots.case_figures(case_figure_data(s, case), case), out, save_figure
            ),
        )
    for steps in (40, 80):
        pair = [runs[f"n{steps}-{m}"] for m in ("conventional", "improved")]
        found[f"errors-n{steps}"] = (
            lambda out, pair=pair: saved({"e": before.errors_figure(pair)}, out, save_before),
            lambda out, pair=pair: saved(
                {"e": study_plots.time_errors_figure(time_errors(pair))}, out, save_figure
            ),
        )
    found["force-residuals"] = (
        lambda out: saved({"r": before.residuals_figure(runs)}, out, save_before),
        lambda out: saved({"r": study_plots.residuals_figure(residuals(runs))}, out, save_figure),
    )
    found["convergence"] = (
        lambda out: saved({"c": before.convergence_figure(errors, shown)}, out, save_before),
        lambda out: saved({"c": study_plots.convergence_figure(errors, shown)}, out, save_figure),
    )
    for name, old, new in (
        ("design-velocity", before.design_velocity_figure, study_plots.design_velocity_figure),
        ("design-errors", before.design_error_figure, study_plots.design_error_figure),
    ):
        found[name] = (
            lambda out, old=old: saved({"d": old(design)}, out, save_before),
            lambda out, new=new: saved({"d": new(design)}, out, save_figure),
        )
    found["design-sawtooth"] = (
        None,
        lambda out: saved({"s": study_plots.sawtooth_figure(offsets)}, out, save_figure),
    )
    found["sensitivity"] = (
        None,
        lambda out: saved(
            {"s": study_plots.sensitivity_figure(ratios, [40, 80])}, out, save_figure
        ),
    )
    found["workprecision"] = (
        None,
        lambda out: saved(
            {
                "w": study_plots.workprecision_figure(
                    cost, "rhs_calls", "right-hand-side calls (one run)"
                )
            },
            out,
            save_figure,
        ),
    )
    return found


def seconds(draw: Draw, out: Path) -> float:
    start = time.perf_counter()
    draw(out)
    return time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--results", type=Path, default=Path("results"))
    parser.add_argument("--base", default="2eec924")
    args = parser.parse_args()
    if not (args.results / "studies" / "design" / "design.parquet").is_file():
        sys.exit(f"bench_figures: no built results in {args.results}; run snakemake -c2 first")
    with tempfile.TemporaryDirectory(prefix="bench-figures-") as tmp:
        folder = Path(tmp) / "base"
        try:
            measure(tasks(args.results, figure_code_before(args.base, folder)), args.repeats)
        finally:
            subprocess.run(
                ["git", "-C", str(HERE), "worktree", "remove", "--force", str(folder)],
                check=False,
                capture_output=True,
            )


def measure(found: dict[str, tuple[Draw | None, Draw]], repeats: int) -> None:
    """Time each figure old and new over ``repeats`` counted rounds; print the medians."""
    times: dict[str, dict[str, list[float]]] = {n: {"old": [], "new": []} for n in found}
    with tempfile.TemporaryDirectory() as scratch:
        out = Path(scratch)
        for round_ in range(repeats + 1):
            for name, (old, new) in found.items():
                for label, draw in (("old", old), ("new", new)):
                    if draw is not None:
                        elapsed = seconds(draw, out)
                        if round_:
                            times[name][label].append(elapsed)
            print(f"round {round_}/{repeats}", file=sys.stderr)
    print(f"medians of {repeats} interleaved rounds, PDF and PNG of each figure")
    print(f"{'figure':24s} {'before (s)':>11s} {'now (s)':>9s} {'before/now':>11s}")
    for name, got in times.items():
        new = statistics.median(got["new"])
        if got["old"]:
            old = statistics.median(got["old"])
            print(f"{name:24s} {old:11.3f} {new:9.3f} {old / new:11.2f}")
        else:
            print(f"{name:24s} {'-':>11s} {new:9.3f} {'(new)':>11s}")


if __name__ == "__main__":
    main()
