"""The ``piperobot`` command line: simulate, exact, metrics, design, and the config checks.

Every input is validated before anything is computed or written; a bad one
ends the program with exit status 2 and one line on stderr that names the
option and what it allows. Ctrl-C ends it quietly with status 130.
"""

from __future__ import annotations

import argparse
import math
import os
import shutil
import sys
import time
from collections.abc import Sequence
from importlib.metadata import version
from pathlib import Path

import pandas as pd
from pydantic import BaseModel, ValidationError

from piperobot.config import (
    Case,
    ConfigError,
    DesignStudy,
    ExactRun,
    ModelParams,
    config_schema,
    error_message,
    short_repr,
)
from piperobot.configfile import load_config_files
from piperobot.io import OutputError, SamplesError, read_samples, write_output, write_samples
from piperobot.metrics import METRIC_NAMES, compare_metrics, compute_metrics, metrics_json
from piperobot.numerics.exact import exact_samples, solve_exact
from piperobot.numerics.methods import SimulationError, simulate

#: Command-line spelling of each validated field.
OPTION_NAMES = {
    "steps_per_period": "--steps-per-period",
    "T": "--time-step",
    "method": "--method",
    "periods": "--periods",
    "points_per_period": "--points-per-period",
    **{name: f"--{name}" for name in ModelParams.model_fields},
}
#: Options a whole-run check (e.g. the step limit) is about.
RUN_OPTIONS = {
    "simulate": "--steps-per-period/--time-step/--periods",
    "exact": "--points-per-period/--periods",
    "design": "--f/--h1/--x0/--v0",
    "design-study": "--periods/--steps-per-period/--omega-num",
}
#: Columns of a metrics table that must hold numbers (others compare as text).
NUMERIC_COLUMNS = (*METRIC_NAMES, "steps_per_period", "T")


class UsageError(Exception):
    """A bad command-line input; its message is the one line shown to the user."""


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # one line, no usage block
        self.exit(2, f"{self.prog}: error: {message}\n")


def build_parser() -> argparse.ArgumentParser:
    """Build the argument parser of the ``piperobot`` command."""
    parser = _Parser(prog="piperobot", description=__doc__.splitlines()[0])
    parser.add_argument("--version", action="version", version=f"%(prog)s {version('piperobot')}")
    commands = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    def command(name: str, summary: str, description: str) -> argparse.ArgumentParser:
        return commands.add_parser(name, help=summary, description=description)

    simulate_cmd = command(
        "simulate",
        "integrate one case to a Parquet file",
        "Integrate x'' + 2h x' = f sin(w t) with Newmark's average-acceleration scheme, "
        "conventionally or with the reduced step at every zero of the velocity, and write "
        "the samples (t, x, v, a, va, P, coef, crossing) to a Parquet file.",
    )
    step = simulate_cmd.add_mutually_exclusive_group(required=True)
    step.add_argument("--steps-per-period", type=int, metavar="N", help="T = (2 pi / w) / N")
    step.add_argument("--time-step", type=float, metavar="T", help="the time step itself")
    simulate_cmd.add_argument(
        "--method",
        required=True,
        choices=["conventional", "improved"],
        help="friction treatment at the velocity's sign changes",
    )
    _add_run_options(simulate_cmd)

    exact_cmd = command(
        "exact",
        "sample the exact solution to a Parquet file",
        "Sample the closed-form piecewise solution on a uniform grid and at every switch "
        "of the velocity's sign, with the columns of a simulation.",
    )
    exact_cmd.add_argument(
        "--points-per-period",
        type=int,
        default=400,
        metavar="N",
        help="uniform samples per period, besides every switch (default 400)",
    )
    _add_run_options(exact_cmd)

    metrics_cmd = command(
        "metrics",
        "print the metrics of a samples file",
        "Score a samples file against the exact solution of its own run and print the "
        "metrics as one JSON object (a missing value is null).",
    )
    metrics_cmd.add_argument(
        "file", type=Path, metavar="FILE.parquet", help="written by simulate or exact"
    )

    check_cmd = command(
        "check-config",
        "validate a pipeline config file",
        "Validate FILE merged over ./config.yaml, the way `snakemake --configfile FILE` "
        "merges it, and list the cases Snakemake would run. Exit 0 valid, 2 invalid.",
    )
    check_cmd.add_argument(
        "path", type=Path, metavar="FILE", help="a YAML config (config.yaml itself, or yours)"
    )

    compare_cmd = command(
        "compare-metrics",
        "list metrics that moved from a baseline; exit 1 if any did",
        "Compare two metrics tables by case and list every value that moved beyond "
        "atol + rtol * |baseline|. Exit 0 nothing moved, 1 something moved, 2 bad input.",
    )
    compare_cmd.add_argument("new", type=Path, metavar="NEW.csv", help="the table just made")
    compare_cmd.add_argument(
        "baseline", type=Path, metavar="BASELINE.csv", help="the committed table"
    )
    compare_cmd.add_argument("--rtol", type=float, default=1e-9, help="default 1e-9")
    compare_cmd.add_argument("--atol", type=float, default=1e-12, help="default 1e-12")

    design_cmd = command(
        "design",
        "compute a design map to a Parquet file",
        "Compute the design map outside Snakemake, as the pipeline does: at every (omega, "
        "h_ratio) point the exact steady drift and mean velocity, and for each method and "
        "step size the drift over the last period with its relative error. Defaults are "
        "those of studies.design. A progress bar goes to stderr when the work takes more "
        "than a second and stderr is a terminal.",
    )
    defaults = DesignStudy()
    shown = " ".join
    for flag, kind, many, default, metavar, what in (
        ("--omega-start", float, False, defaults.omega.start, "W", "lowest omega"),
        ("--omega-stop", float, False, defaults.omega.stop, "W", "highest omega"),
        ("--omega-num", int, False, defaults.omega.num, "N", "frequencies, evenly spaced"),
        ("--h-ratio", float, True, defaults.h_ratio, "R", "h2/h1 values in [0, 1)"),
        ("--steps-per-period", int, True, defaults.steps_per_period, "N", "step sizes"),
        ("--periods", int, False, defaults.periods, "K", "periods of each numerical run"),
    ):
        text = shown(f"{v:g}" for v in default) if many else f"{default:g}"
        design_cmd.add_argument(
            flag,
            type=kind,
            nargs="+" if many else None,
            default=default,
            metavar=metavar,
            help=f"{what} (default {text})",
        )
    design_cmd.add_argument(
        "--method",
        nargs="+",
        choices=["conventional", "improved"],
        default=defaults.method,
        help="methods (default both)",
    )
    for name in ("f", "h1", "x0", "v0"):
        default = ModelParams.model_fields[name].default
        design_cmd.add_argument(
            f"--{name}", type=float, default=default, help=f"{default} by default"
        )
    design_cmd.add_argument(
        "--out", required=True, metavar="FILE.parquet", help="where to write the table"
    )

    schema_cmd = command(
        "schema",
        "print the JSON Schema of config.yaml",
        "Print (or write) the JSON Schema of config.yaml, generated from the models that "
        "validate it.",
    )
    schema_cmd.add_argument("--out", metavar="FILE.json", help="write it here instead of stdout")
    return parser


def _add_run_options(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--periods",
        type=float,
        default=10.0,
        metavar="K",
        help="duration in excitation periods (default 10)",
    )
    for name, field in ModelParams.model_fields.items():
        parser.add_argument(
            f"--{name}", type=float, default=field.default, help=f"{field.default} by default"
        )
    # a str, not a Path: Path("dir/") drops the slash that marks a folder
    parser.add_argument("--out", required=True, metavar="FILE.parquet", help="where to write")


def _validate(
    model: type[BaseModel], values: dict, command: str, options: dict | None = None
) -> BaseModel:
    """Validate ``values``; a bad one becomes a one-line error naming its option.

    ``options`` maps field names to options (default :data:`OPTION_NAMES`);
    a check of the whole run is reported under :data:`RUN_OPTIONS`.
    """
    try:
        return model.model_validate(values)
    except ValidationError as error:
        item = error.errors(include_url=False)[0]
        field = next((str(p) for p in reversed(item["loc"]) if isinstance(p, str)), "")
        option = (options or OPTION_NAMES).get(field) or RUN_OPTIONS[command]
        message = error_message(item).replace("Input should be", "must be")
        got = f" (got {short_repr(item['input'])})" if field else ""
        raise UsageError(f"{option}: {message}{got}") from None


def _model_values(args: argparse.Namespace) -> dict:
    return {name: getattr(args, name) for name in ModelParams.model_fields}


def _run_simulate(args: argparse.Namespace) -> None:
    case = _validate(
        Case,
        {
            "model": _model_values(args),
            "steps_per_period": args.steps_per_period,
            "T": args.time_step,
            "method": args.method,
            "periods": args.periods,
        },
        "simulate",
    )
    try:
        samples = simulate(case)
    except SimulationError as error:
        raise UsageError(str(error)) from None
    _write(lambda: write_samples(samples, case, args.out))


def _run_exact(args: argparse.Namespace) -> None:
    run = _validate(
        ExactRun,
        {
            "model": _model_values(args),
            "periods": args.periods,
            "points_per_period": args.points_per_period,
        },
        "exact",
    )
    solution = solve_exact(run.model, run.t_end)
    samples = exact_samples(solution, run.points_per_period)
    _write(lambda: write_samples(samples, run, args.out))


def _write(write) -> None:
    try:
        write()
    except OutputError as error:
        raise UsageError(f"--out: {error}") from None


def _run_metrics(args: argparse.Namespace) -> None:
    try:
        samples, run = read_samples(args.file)
    except SamplesError as error:
        raise UsageError(f"FILE: {args.file}: {error}") from None
    print(metrics_json(compute_metrics(samples, run)), end="")


def _run_check_config(args: argparse.Namespace) -> None:
    base = Path("config.yaml")
    paths = [args.path]
    if base.is_file() and not (args.path.exists() and base.samefile(args.path)):
        paths = [base, args.path]
    try:
        settings = load_config_files(paths)
    except ConfigError as error:
        raise UsageError(str(error).splitlines()[0]) from None
    problem = settings.paper_problem()
    if problem is None and settings.paper.pdf == "always" and shutil.which("latexmk") is None:
        problem = "paper.pdf: 'always' but latexmk is not installed here"
    if problem:
        raise UsageError(problem)
    ids = list(settings.case_list())
    shown = ", ".join(ids[:12]) + (f", ... ({len(ids) - 12} more)" if len(ids) > 12 else "")
    merged = f" (merged over {base})" if len(paths) == 2 else ""
    print(f"{args.path}: valid{merged}; {len(ids)} cases: {shown}")


def _read_metrics_table(label: str, path: Path) -> pd.DataFrame:
    try:
        table = pd.read_csv(path, encoding="utf-8", keep_default_na=True)
    except FileNotFoundError:
        raise UsageError(f"{label}: {path}: no such file") from None
    except UnicodeDecodeError:
        raise UsageError(f"{label}: {path}: not UTF-8 text") from None
    except pd.errors.EmptyDataError:
        raise UsageError(f"{label}: {path}: empty") from None
    except (OSError, pd.errors.ParserError) as error:
        reason = " ".join(str(error).split())[:200]
        raise UsageError(f"{label}: cannot read {path}: {reason}") from None
    if "case" not in table.columns:
        raise UsageError(f"{label}: {path} has no 'case' column")
    repeated = table["case"][table["case"].duplicated()]
    if len(repeated):
        raise UsageError(f"{label}: {path}: case {repeated.iloc[0]!r} appears more than once")
    for column in table.columns:
        if column in NUMERIC_COLUMNS:
            numbers = pd.to_numeric(table[column], errors="coerce")
            bad = numbers.isna() & table[column].notna()
            if bad.any():
                row = int(bad.to_numpy().nonzero()[0][0])
                raise UsageError(
                    f"{label}: {path}: {column} of case {table['case'].iloc[row]!r} is not "
                    f"a number (got {short_repr(table[column].iloc[row])})"
                )
            table[column] = numbers
    return table


def _run_compare_metrics(args: argparse.Namespace) -> int:
    for name in ("rtol", "atol"):
        value = getattr(args, name)
        if not (math.isfinite(value) and value >= 0):
            raise UsageError(f"--{name}: must be a finite number >= 0 (got {value!r})")
    new = _read_metrics_table("NEW", args.new)
    baseline = _read_metrics_table("BASELINE", args.baseline)
    moved = compare_metrics(new, baseline, rtol=args.rtol, atol=args.atol)
    if moved.empty:
        print(f"no metric moved beyond rtol={args.rtol:g}, atol={args.atol:g}")
        return 0
    print(f"{len(moved)} values moved beyond rtol={args.rtol:g}, atol={args.atol:g}:")
    print(moved.to_string(index=False, float_format=lambda v: f"{v:.10g}"))
    return 1


DESIGN_OPTIONS = {
    "start": "--omega-start",
    "stop": "--omega-stop",
    "num": "--omega-num",
    "h_ratio": "--h-ratio",
    "steps_per_period": "--steps-per-period",
    "method": "--method",
    "periods": "--periods",
}


def _run_design(args: argparse.Namespace) -> None:
    from piperobot.io import write_table
    from piperobot.studies.design import design_points, design_table

    values = {
        "omega": {"start": args.omega_start, "stop": args.omega_stop, "num": args.omega_num},
        "h_ratio": args.h_ratio,
        "steps_per_period": args.steps_per_period,
        "method": args.method,
        "periods": args.periods,
    }
    study = _validate(DesignStudy, values, "design-study", DESIGN_OPTIONS)
    base = {"omega": 1.0, "h2": 0.0, **{n: getattr(args, n) for n in ("f", "h1", "x0", "v0")}}
    model = _validate(ModelParams, base, "design")
    progress = ProgressBar("design", "points")
    try:
        table = design_table(study, model, design_points(study), progress)
    finally:
        progress.close()
    _write(lambda: write_table(table, study.model_dump_json(), args.out))


class ProgressBar:
    """A one-line progress bar on stderr, shown only on a terminal and after ``delay`` s."""

    def __init__(self, label: str, unit: str, delay: float = 1.0, stream=None) -> None:
        self.label, self.unit, self.delay = label, unit, delay
        self.stream = stream or sys.stderr
        self.start = time.monotonic()
        self.shown = False

    def __call__(self, done: int, total: int) -> None:
        """Show that ``done`` of ``total`` units are finished."""
        elapsed = time.monotonic() - self.start
        if not self.stream.isatty() or (not self.shown and elapsed < self.delay):
            return
        width = 30
        filled = round(width * done / total) if total else width
        bar = "#" * filled + "-" * (width - filled)
        self.stream.write(f"\r{self.label} [{bar}] {done}/{total} {self.unit}, {elapsed:.0f} s")
        self.stream.flush()
        self.shown = True

    def close(self) -> None:
        """End the bar's line, if one was drawn."""
        if self.shown:
            self.stream.write("\n")
            self.stream.flush()


def _run_schema(args: argparse.Namespace) -> None:
    import json

    text = json.dumps(config_schema(), indent=2, sort_keys=True) + "\n"
    if args.out is None:
        print(text, end="")
    else:
        _write(lambda: write_output(text.encode(), args.out))


COMMANDS = {
    "simulate": _run_simulate,
    "exact": _run_exact,
    "metrics": _run_metrics,
    "check-config": _run_check_config,
    "compare-metrics": _run_compare_metrics,
    "schema": _run_schema,
    "design": _run_design,
}


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; return the exit status."""
    try:
        parser = build_parser()
        try:
            args = parser.parse_args(argv)
        except SystemExit as stop:  # argparse has printed its one line (or --help)
            return int(stop.code or 0)
        try:
            return COMMANDS[args.command](args) or 0
        except UsageError as error:
            print(f"piperobot {args.command}: error: {error}", file=sys.stderr)
            return 2
    except KeyboardInterrupt:
        return 130
    except BrokenPipeError:  # e.g. `piperobot schema | head`
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 1


if __name__ == "__main__":
    sys.exit(main())
