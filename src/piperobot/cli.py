"""Command line: ``piperobot simulate | exact | metrics | check-config | compare-metrics``.

Every input is validated before anything is computed or written; a bad one
ends the program with exit status 2 and one line on stderr that names the
option and what it allows.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from collections.abc import Sequence
from pathlib import Path

import pandas as pd
from pydantic import BaseModel, ValidationError

from piperobot.config import (
    Case,
    ConfigError,
    ExactRun,
    ModelParams,
    config_schema,
    load_config_file,
)
from piperobot.exact import exact_samples, solve_exact
from piperobot.io import read_samples, write_samples
from piperobot.methods import simulate
from piperobot.metrics import compare_metrics, compute_metrics

#: Command-line spelling of each validated field.
OPTION_NAMES = {
    "steps_per_period": "--steps-per-period",
    "T": "--time-step",
    "method": "--method",
    "integrator": "--integrator",
    "periods": "--periods",
    "points_per_period": "--points-per-period",
    **{name: f"--{name}" for name in ModelParams.model_fields},
}


class UsageError(Exception):
    """A bad command-line input; its message is the one line shown to the user."""


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # one line, no usage block
        self.exit(2, f"{self.prog}: error: {message}\n")


def build_parser() -> argparse.ArgumentParser:
    """Build the argument parser of the ``piperobot`` command."""
    parser = _Parser(prog="piperobot", description=__doc__.splitlines()[0])
    commands = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    simulate_cmd = commands.add_parser("simulate", help="integrate one case to a Parquet file")
    step = simulate_cmd.add_mutually_exclusive_group(required=True)
    step.add_argument("--steps-per-period", type=int, metavar="N", help="T = period / N")
    step.add_argument("--time-step", type=float, metavar="T", help="the time step itself")
    simulate_cmd.add_argument(
        "--method", required=True, metavar="M", help="conventional | improved"
    )
    simulate_cmd.add_argument(
        "--integrator", default="newmark", metavar="I", help="newmark (the only one so far)"
    )
    _add_run_options(simulate_cmd)

    exact_cmd = commands.add_parser("exact", help="sample the exact solution to a Parquet file")
    exact_cmd.add_argument(
        "--points-per-period",
        type=int,
        default=400,
        metavar="N",
        help="uniform samples per period, besides every switch (default 400)",
    )
    _add_run_options(exact_cmd)

    metrics_cmd = commands.add_parser("metrics", help="print the metrics of a samples file")
    metrics_cmd.add_argument("file", type=Path, metavar="FILE.parquet")

    check_cmd = commands.add_parser("check-config", help="validate a pipeline config file")
    check_cmd.add_argument("path", type=Path, metavar="PATH")

    compare_cmd = commands.add_parser(
        "compare-metrics", help="list metrics that moved from a baseline; exit 1 if any did"
    )
    compare_cmd.add_argument("new", type=Path, metavar="NEW.csv")
    compare_cmd.add_argument("baseline", type=Path, metavar="BASELINE.csv")
    compare_cmd.add_argument("--rtol", type=float, default=1e-9, help="default 1e-9")
    compare_cmd.add_argument("--atol", type=float, default=1e-12, help="default 1e-12")

    schema_cmd = commands.add_parser("schema", help="print the JSON Schema of config.yaml")
    schema_cmd.add_argument("--out", type=Path, metavar="FILE.json", help="write it here")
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
    parser.add_argument("--out", type=Path, required=True, metavar="FILE.parquet")


def _validate(model: type[BaseModel], values: dict) -> BaseModel:
    try:
        return model.model_validate(values)
    except ValidationError as error:
        item = error.errors(include_url=False)[0]
        field = next((str(p) for p in reversed(item["loc"]) if isinstance(p, str)), "")
        option = OPTION_NAMES.get(field, field)
        message = item["msg"].replace("Input should be", "must be")
        raise UsageError(f"{option}: {message} (got {item.get('input')!r})") from None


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
            "integrator": args.integrator,
            "periods": args.periods,
        },
    )
    write_samples(simulate(case), case, args.out)


def _run_exact(args: argparse.Namespace) -> None:
    run = _validate(
        ExactRun,
        {
            "model": _model_values(args),
            "periods": args.periods,
            "points_per_period": args.points_per_period,
        },
    )
    solution = solve_exact(run.model, run.t_end)
    write_samples(exact_samples(solution, run.points_per_period), run, args.out)


def _run_metrics(args: argparse.Namespace) -> None:
    if not args.file.is_file():
        raise UsageError(f"FILE: no such file: {args.file}")
    try:
        samples, run = read_samples(args.file)
    except (ValueError, OSError) as error:
        raise UsageError(f"FILE: cannot read {args.file}: {error}") from None
    values = compute_metrics(samples, run)
    print(json.dumps({k: None if _is_nan(v) else v for k, v in values.items()}))


def _run_check_config(args: argparse.Namespace) -> None:
    try:
        settings = load_config_file(args.path)
    except ConfigError as error:
        raise UsageError(f"{args.path}: {error}".replace("\n", f"\n{args.path}: ")) from None
    cases = settings.case_list()
    print(f"{args.path}: valid; {len(cases)} cases: {', '.join(cases)}")


def _run_compare_metrics(args: argparse.Namespace) -> int:
    for name in ("rtol", "atol"):
        value = getattr(args, name)
        if not (math.isfinite(value) and value >= 0):
            raise UsageError(f"--{name}: must be a finite number >= 0 (got {value!r})")
    tables = []
    for label, path in (("NEW", args.new), ("BASELINE", args.baseline)):
        try:
            tables.append(pd.read_csv(path))
        except (OSError, pd.errors.ParserError) as error:
            raise UsageError(f"{label}: cannot read {path}: {error}") from None
        if "case" not in tables[-1].columns:
            raise UsageError(f"{label}: {path} has no 'case' column")
    moved = compare_metrics(*tables, rtol=args.rtol, atol=args.atol)
    if moved.empty:
        print(f"no metric moved beyond rtol={args.rtol:g}, atol={args.atol:g}")
        return 0
    print(f"{len(moved)} values moved beyond rtol={args.rtol:g}, atol={args.atol:g}:")
    print(moved.to_string(index=False, float_format=lambda v: f"{v:.10g}"))
    return 1


def _run_schema(args: argparse.Namespace) -> None:
    text = json.dumps(config_schema(), indent=2, sort_keys=True) + "\n"
    if args.out is None:
        print(text, end="")
    else:
        args.out.write_text(text)


def _is_nan(value: float | int) -> bool:
    return isinstance(value, float) and math.isnan(value)


COMMANDS = {
    "simulate": _run_simulate,
    "exact": _run_exact,
    "metrics": _run_metrics,
    "check-config": _run_check_config,
    "compare-metrics": _run_compare_metrics,
    "schema": _run_schema,
}


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; return the exit status."""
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


if __name__ == "__main__":
    sys.exit(main())
