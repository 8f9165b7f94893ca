"""The ``piperobot`` command line: simulate, exact, metrics, design, and the config checks.

Every input is validated before anything is computed or written; a bad one
ends the program with exit status 2 and one line on stderr that names the
option and what it allows. Ctrl-C ends it quietly with status 130.

Only the standard library is imported at the top, and each command imports
what it needs inside :func:`main`, whose handler turns Ctrl-C into status
130 however early it comes.
"""

from __future__ import annotations

import argparse
import os
import re
import signal
import sys
from collections.abc import Callable, Sequence
from typing import Any, get_args

#: Command-line spelling of each validated field (and ``--<name>`` of each model field).
OPTION_NAMES = {
    "steps_per_period": "--steps-per-period",
    "T": "--time-step",
    "method": "--method",
    "periods": "--periods",
    "points_per_period": "--points-per-period",
    "repeats": "--repeats",
    "start": "--omega-start",
    "stop": "--omega-stop",
    "num": "--omega-num",
    "h_ratio": "--h-ratio",
    "forcing": "--forcing",
    "model": "--h1/--h2/--omega",
}
#: Options a check of the whole run (e.g. the step limit) is about.
RUN_OPTIONS = {
    "simulate": "--steps-per-period/--time-step/--periods",
    "exact": "--points-per-period/--periods",
    "design": "--periods/--steps-per-period/--omega-num",
    "advise": "--periods/--repeats",
}


#: What each model option is, in --help (the model is dimensionless).
MODEL_HELP = {
    "omega": "forcing frequency w",
    "f": "forcing amplitude",
    "h1": "friction coefficient h1 of backward motion and rest (2h = 2 h1 where x' <= 0)",
    "h2": "friction coefficient h2 of forward motion (2h = 2 h2 where x' > 0)",
    "x0": "initial displacement",
    "v0": "initial velocity",
}
#: The one suffix the file of ``--out`` may have, by command.
OUT_SUFFIXES = {
    "simulate": ".parquet",
    "exact": ".parquet",
    "design": ".parquet",
    "schema": ".json",
    "advise": ".csv",
}
#: An option of one command that another spells differently: the hint of its error.
CLOSE_OPTIONS = {
    ("design", "--h2"): "--h-ratio (the map sets h2 = h_ratio * h1 at each point)",
}


class UsageError(Exception):
    """A bad command-line input; its message is the one line shown to the user."""


#: What each option's --help says of a repeat (added by :class:`_Store`).
REPEAT_ADDS = "repeats add their values"
REPEAT_REFUSED = "not repeatable"


class _Store(argparse.Action):
    """Store an option's value; a repeated option adds its values, or is refused.

    argparse keeps the last of a repeated option, so ``--h-ratio 0 --h-ratio
    0.5`` would silently drop 0: an option of several values adds those of
    every repeat (the first replaces the default), one of a single value is
    refused with one line. The --help of each option says which.
    """

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self.adds = self.nargs in ("+", "*")
        if self.option_strings and self.help != argparse.SUPPRESS:
            rule = REPEAT_ADDS if self.adds else REPEAT_REFUSED
            self.help = f"{self.help}; {rule}" if self.help else rule

    def __call__(
        self,
        parser: argparse.ArgumentParser,
        namespace: argparse.Namespace,
        values: Any,
        option_string: str | None = None,
    ) -> None:
        # the options seen so far, kept on the namespace: it is new for each parse
        given = namespace.__dict__.setdefault("_given", set())
        if self.dest not in given:
            given.add(self.dest)
        elif self.adds:
            values = [*getattr(namespace, self.dest), *values]
        else:
            parser.error(f"{self.option_strings[0]} given twice; give it once")
        setattr(namespace, self.dest, values)


class _Parser(argparse.ArgumentParser):
    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        # every option stored without an explicit action, in groups too, is a _Store
        self.register("action", None, _Store)
        self.register("action", "store", _Store)
        # what Python 3.13 takes for a negative number: -1e0, -5., -1E3 are
        # values, not options, on every Python this package supports
        self._negative_number_matcher = re.compile(r"-\.?\d")

    def error(self, message: str) -> Any:  # one line, no usage block
        self.exit(2, f"{self.prog}: error: {message}\n")


def _shown(value: Any) -> str:
    """Show a default in --help: ``0.1``, ``400``, ``conventional improved``."""
    if isinstance(value, list | tuple):
        return " ".join(_shown(v) for v in value)
    return f"{value:g}" if isinstance(value, float) else str(value)


def build_parser() -> argparse.ArgumentParser:
    """Build the argument parser of the ``piperobot`` command.

    Every choice and default is the validating model's (:mod:`piperobot.config`),
    and every option's --help shows its default, or that it is required.
    """
    from importlib.metadata import version

    from piperobot.config import (
        METHODS,
        Case,
        DesignStudy,
        ExactRun,
        Forcing,
        ModelParams,
        Spacing,
    )

    # the module docstring's first line, without its reST markup
    parser = _Parser(prog="piperobot", description=__doc__.splitlines()[0].replace("``", ""))
    parser.add_argument("--version", action="version", version=f"%(prog)s {version('piperobot')}")
    commands = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    parser.commands = {}  # type: ignore[attr-defined]

    def command(name: str, summary: str, description: str) -> argparse.ArgumentParser:
        sub = commands.add_parser(name, help=summary, description=description)
        parser.commands[name] = sub  # type: ignore[attr-defined]
        return sub

    def model_options(sub: argparse.ArgumentParser, names: Sequence[str]) -> None:
        for name in names:
            default = ModelParams.model_fields[name].default
            sub.add_argument(
                f"--{name}",
                type=float,
                default=default,
                help=f"{MODEL_HELP[name]} (default {_shown(default)})",
            )

    def out_option(sub: argparse.ArgumentParser, what: str) -> None:
        # a str, not a Path: Path("dir/") drops the slash that marks a folder
        sub.add_argument(
            "--out",
            required=True,
            metavar="FILE.parquet",
            help=f"{what}, a .parquet file (required)",
        )

    simulate = command(
        "simulate",
        "integrate one case to a Parquet file",
        "Integrate x'' + 2h x' = f sin(w t) (dimensionless; 2h = 2 h2 where x' > 0, 2 h1 "
        "otherwise) with Newmark's average-acceleration scheme, conventionally or with the "
        "reduced step at every zero of the velocity, and write the samples (t, x, v, a, va, "
        "P, coef, crossing) to a Parquet file.",
    )
    step = simulate.add_mutually_exclusive_group(required=True)
    step.add_argument(
        "--steps-per-period",
        type=int,
        metavar="N",
        help="T = (2 pi / w) / N (this or --time-step is required)",
    )
    step.add_argument(
        "--time-step",
        type=float,
        metavar="T",
        help="the time step itself (this or --steps-per-period is required)",
    )
    simulate.add_argument(
        "--method",
        required=True,
        choices=METHODS,
        help="friction treatment at the switches (required)",
    )

    exact = command(
        "exact",
        "sample the exact solution to a Parquet file",
        "Sample the closed-form piecewise solution on a uniform grid and at every switch "
        "of the velocity's sign, with the columns of a simulation.",
    )
    points = ExactRun.model_fields["points_per_period"].default
    exact.add_argument(
        "--points-per-period",
        type=int,
        default=points,
        metavar="N",
        help=f"uniform samples per period, besides every switch (default {points})",
    )
    for sub, run in ((simulate, Case), (exact, ExactRun)):
        periods = run.model_fields["periods"].default
        sub.add_argument(
            "--periods",
            type=float,
            default=periods,
            metavar="K",
            help=f"duration in periods (default {_shown(periods)})",
        )
        model_options(sub, list(ModelParams.model_fields))
        out_option(sub, "where to write")

    metrics = command(
        "metrics",
        "print the metrics of a samples file",
        "Score a samples file against the exact solution of its own run and print the "
        "metrics as one JSON object (a missing value is null).",
    )
    metrics.add_argument("file", metavar="FILE.parquet", help="written by simulate or exact")

    check = command(
        "check-config",
        "validate a pipeline config file",
        "Validate FILE merged over ./config.yaml, the way `snakemake --configfile FILE` "
        "merges it, and list the cases Snakemake would run. Exit 0 valid, 2 invalid.",
    )
    check.add_argument("path", metavar="FILE", help="a YAML config (config.yaml itself, or yours)")

    compare = command(
        "compare-metrics",
        "list metrics that moved from a baseline; exit 1 if any did",
        "Compare two metrics tables by case and list every metric value that moved beyond "
        "atol + rtol * |baseline| (the case's parameter columns, such as omega or method, "
        "are not compared). Exit 0 nothing moved, 1 something moved, 2 bad input.",
    )
    compare.add_argument("new", metavar="NEW.csv", help="the table just made")
    compare.add_argument("baseline", metavar="BASELINE.csv", help="the committed table")
    compare.add_argument("--rtol", type=float, default=1e-9, help="default 1e-9")
    compare.add_argument("--atol", type=float, default=1e-12, help="default 1e-12")

    design = command(
        "design",
        "compute a design map to a Parquet file",
        "Compute the design map outside Snakemake, as the pipeline does: at every (omega, "
        "h_ratio) point the exact steady drift and mean velocity, and for each method and "
        "step size the drift over the last period with its relative error. The defaults "
        "are those of config.yaml's studies.design (the paper's map). A progress bar goes "
        "to stderr when the work takes more than a second and stderr is a terminal.",
    )
    study = DesignStudy()
    for flag, kind, default, metavar, what in (
        ("--omega-start", float, study.omega.start, "W", "lowest omega"),
        ("--omega-stop", float, study.omega.stop, "W", "highest omega"),
        ("--omega-num", int, study.omega.num, "N", "frequencies"),
        ("--periods", int, study.periods, "K", "periods of each numerical run"),
    ):
        design.add_argument(
            flag, type=kind, default=default, metavar=metavar, help=f"{what} (default {default:g})"
        )
    for flag, kind, defaults, metavar, what in (
        ("--h-ratio", float, study.h_ratio, "R", "h2/h1 values in [0, 1)"),
        ("--steps-per-period", int, study.steps_per_period, "N", "step sizes"),
    ):
        design.add_argument(
            flag,
            type=kind,
            nargs="+",
            default=defaults,
            metavar=metavar,
            help=f"{what} (default {_shown(defaults)})",
        )
    design.add_argument(
        "--omega-spacing",
        choices=get_args(Spacing),
        default=study.omega.spacing,
        help=f"evenly in log(omega) or in omega (default {study.omega.spacing})",
    )
    design.add_argument(
        "--method",
        nargs="+",
        choices=METHODS,
        default=study.method,
        help=f"friction treatments (default {_shown(study.method)})",
    )
    design.add_argument(
        "--forcing",
        nargs="+",
        choices=get_args(Forcing),
        default=study.forcing,
        help=f"f fixed, or f omega^2 of an unbalanced rotor (default {_shown(study.forcing)})",
    )
    model_options(design, ("f", "h1", "x0", "v0"))
    out_option(design, "where to write the table")

    from piperobot.config import WorkPrecisionStudy

    wp = WorkPrecisionStudy()
    advise = command(
        "advise",
        "which method reaches an error target cheapest, for a model",
        "Run the work-precision study (config.yaml's studies.workprecision: both Newmark "
        "methods over their ladder with the search for each target's step, the improved one "
        "in a batch, scipy's solve_ivp solvers and CVODE over rtol) for the model given, "
        "score every run on the common grid against the exact solution, and print per target "
        "of the largest displacement error (1e-2 ... 1e-6) the cheapest setting of each "
        "series in right-hand-side calls and in CPU time, and the verdict; the rows go to "
        "--out as CSV. CPU times are medians of --repeats runs on this machine and differ "
        "between runs; the calls do not. It took 91 s with the defaults on a 2-core AMD EPYC "
        "machine (two runs: 91.7 s and 90.9 s; docs/cli.md).",
    )
    advise.add_argument(
        "--periods",
        type=float,
        default=wp.periods,
        metavar="K",
        help=f"duration of each run in periods (default {_shown(wp.periods)})",
    )
    advise.add_argument(
        "--repeats",
        type=int,
        default=wp.repeats,
        metavar="R",
        help=f"timed runs of each setting, the median kept (default {wp.repeats})",
    )
    model_options(advise, list(ModelParams.model_fields))
    advise.add_argument(
        "--out",
        default="advice.csv",
        metavar="FILE.csv",
        help="where to write the rows (default advice.csv)",
    )

    schema = command(
        "schema",
        "print the JSON Schema of config.yaml",
        "Print (or write) the JSON Schema of config.yaml, generated from the models that "
        "validate it.",
    )
    schema.add_argument(
        "--out", metavar="FILE.json", help="write it here instead of stdout (default stdout)"
    )
    return parser


def _validate(
    model: Any, values: dict, command: str, options: dict | None = None, whole: str | None = None
) -> Any:
    """Validate ``values`` with ``model``; a bad one becomes a one-line error naming its option.

    ``options`` adds to :data:`OPTION_NAMES` the options of fields that only
    this command has; ``whole`` names the options a check of all ``values``
    is about (default :data:`RUN_OPTIONS` of the command).
    """
    from pydantic import ValidationError

    from piperobot.config import ModelParams
    from piperobot.config_errors import option_error

    try:
        return model.model_validate(values)
    except ValidationError as error:
        fields = {name: f"--{name}" for name in ModelParams.model_fields}
        names = OPTION_NAMES | fields | (options or {})
        raise UsageError(option_error(error, names, whole or RUN_OPTIONS[command])) from None


def _model_values(args: argparse.Namespace, names: Sequence[str] | None = None) -> dict:
    """Take the model's values from ``args``: those of ``names``, or of every model field."""
    from piperobot.config import ModelParams

    return {name: getattr(args, name) for name in names or list(ModelParams.model_fields)}


def _unknown(parser: argparse.ArgumentParser, args: argparse.Namespace, words: list[str]) -> str:
    """Say which words a command does not know, with the option a reader may have meant."""
    message = f"unrecognized arguments: {' '.join(words)}"
    given = next((w.split("=", 1)[0] for w in words if w.startswith("--")), None)
    if given is None:
        return message
    if hint := CLOSE_OPTIONS.get((args.command, given)):
        return f"{message}; did you mean {hint}?"
    import difflib

    known = parser.commands[args.command]._option_string_actions  # type: ignore[attr-defined]
    close = difflib.get_close_matches(given, [o for o in known if o.startswith("--")], n=1)
    return f"{message}; did you mean {close[0]}?" if close else message


def _check_suffix(args: argparse.Namespace) -> None:
    """Refuse an ``--out`` whose suffix is not that of the file the command writes."""
    suffix = OUT_SUFFIXES.get(args.command)
    out = getattr(args, "out", None)
    if out is None or out.endswith(os.sep) or (os.path.exists(out) and not os.path.isfile(out)):
        return  # a folder (the command's own check says so), or a device such as /dev/null
    if suffix and not out.lower().endswith(suffix):
        raise UsageError(f"--out: {out} does not end in {suffix}, the kind of file written here")


def _checked_out(path: str) -> str:
    """Refuse a path that cannot be written before any work starts."""
    from piperobot.atomic import OutputError, check_output

    try:
        check_output(path)
    except OutputError as error:
        raise UsageError(f"--out: {error}") from None
    return path


def _write(write: Callable[[], None]) -> None:
    from piperobot.atomic import OutputError

    try:
        write()
    except OutputError as error:
        raise UsageError(f"--out: {error}") from None


def _run_simulate(args: argparse.Namespace) -> None:
    from piperobot.config import Case
    from piperobot.io import write_samples
    from piperobot.numerics.methods import SimulationError, simulate_columns

    values = {
        "model": _model_values(args),
        "steps_per_period": args.steps_per_period,
        "T": args.time_step,
        "method": args.method,
        "periods": args.periods,
    }
    case = _validate(Case, values, "simulate")
    out = _checked_out(args.out)
    try:
        samples = simulate_columns(case)
    except SimulationError as error:
        raise UsageError(str(error)) from None
    _write(lambda: write_samples(samples, case, out))


def _run_exact(args: argparse.Namespace) -> None:
    from piperobot.config import ExactRun
    from piperobot.io import write_samples
    from piperobot.numerics.exact import exact_columns, solve_exact

    values = {
        "model": _model_values(args),
        "periods": args.periods,
        "points_per_period": args.points_per_period,
    }
    run = _validate(ExactRun, values, "exact")
    out = _checked_out(args.out)
    samples = exact_columns(solve_exact(run.model, run.t_end), run.points_per_period)
    _write(lambda: write_samples(samples, run, out))


def _run_metrics(args: argparse.Namespace) -> None:
    from piperobot.io import ParquetError, read_samples
    from piperobot.metrics import compute_metrics, metrics_json

    try:
        samples, run = read_samples(args.file)
    except ParquetError as error:
        raise UsageError(f"FILE: {args.file}: {error}") from None
    print(metrics_json(compute_metrics(samples, run)), end="")


def _run_check_config(args: argparse.Namespace) -> None:
    from pathlib import Path

    from piperobot.config import ConfigError
    from piperobot.configfile import plan_config_files
    from piperobot.plan import builds_pdf, listed

    if not args.path:
        raise UsageError("FILE: empty path")
    base, path = Path("config.yaml"), Path(args.path)
    if os.path.lexists(base) and not base.is_file():
        kind = "a dangling link" if not base.exists() else "not a regular file"
        raise UsageError(f"{base} of this folder is {kind}; Snakemake would read it")
    paths = [path]
    if base.is_file() and not (path.exists() and base.samefile(path)):
        paths = [base, path]
    try:
        plan = plan_config_files(paths)
        if problem := plan.paper_problem():
            raise UsageError(problem)
        builds_pdf(plan.config.paper.pdf)  # refuses 'always' where latexmk is not installed
    except ConfigError as error:
        raise UsageError(str(error).splitlines()[0]) from None
    ids = list(plan.cases)
    shown = listed(ids, limit=12)
    merged = f" (merged over {base})" if len(paths) == 2 else ""
    print(f"{args.path}: valid{merged}; {len(ids)} cases: {shown}")


def _run_compare_metrics(args: argparse.Namespace) -> int:
    import math

    from piperobot.baseline import NOT_COMPARED, TableError, compare_metrics, read_metrics_table

    for name in ("rtol", "atol"):
        value = getattr(args, name)
        if not (math.isfinite(value) and value >= 0):
            raise UsageError(f"--{name}: must be a finite number >= 0 (got {value!r})")
    tables = {}
    for label, path in (("NEW", args.new), ("BASELINE", args.baseline)):
        try:
            tables[label] = read_metrics_table(path)
        except TableError as error:
            raise UsageError(f"{label}: {error}") from None
    moved = compare_metrics(tables["NEW"], tables["BASELINE"], rtol=args.rtol, atol=args.atol)
    tolerance = f"rtol={args.rtol:g}, atol={args.atol:g}"
    skipped = sorted(
        {c for table in tables.values() for row in table.values() for c in row} & set(NOT_COMPARED)
    )
    if skipped:
        print(f"metric columns compared; not the case's parameters ({', '.join(skipped)})")
    if moved.empty:
        print(f"no metric moved beyond {tolerance}")
        return 0
    print(f"{len(moved)} values moved beyond {tolerance}:")
    print(moved.to_string(index=False, float_format=lambda v: f"{v:.10g}"))
    return 1


def _run_design(args: argparse.Namespace) -> None:
    from piperobot.config import DesignStudy, ModelParams
    from piperobot.io import write_table
    from piperobot.progress import ProgressBar
    from piperobot.studies.design import design_points, design_table

    values = {
        "omega": {
            "start": args.omega_start,
            "stop": args.omega_stop,
            "num": args.omega_num,
            "spacing": args.omega_spacing,
        },
        "forcing": args.forcing,
        "h_ratio": args.h_ratio,
        "steps_per_period": args.steps_per_period,
        "method": args.method,
        "periods": args.periods,
    }
    study = _validate(DesignStudy, values, "design", {"omega": "--omega-start/--omega-stop"})
    # the map sets omega and h2 at each point; the rest of the model is the user's
    model = _validate(
        ModelParams, _model_values(args, ("f", "h1", "x0", "v0")), "design", whole="--h1"
    )
    if problem := study.damping_problem(model):
        raise UsageError(f"--h1/--omega-start: {problem}")
    out = _checked_out(args.out)
    progress = ProgressBar("design", "steps")
    try:
        table = design_table(study, model, design_points(study), progress)
    finally:
        progress.close()
    _write(lambda: write_table(table, study.model_dump_json(), out))


def _run_advise(args: argparse.Namespace) -> None:
    from piperobot.atomic import write_text
    from piperobot.config import ModelParams, WorkPrecisionStudy
    from piperobot.studies.workprecision import (
        advice,
        advice_verdicts,
        gather_workprecision,
        workprecision_part,
    )

    model = _validate(ModelParams, _model_values(args), "advise", whole="--h1")
    values = {"periods": args.periods, "repeats": args.repeats, "timing": True}
    study = _validate(WorkPrecisionStudy, values, "advise")
    out = _checked_out(args.out)
    parts = []
    for k, part in enumerate(study.parts, start=1):
        print(f"piperobot advise: {part} ({k} of {len(study.parts)})", file=sys.stderr, flush=True)
        parts.append(workprecision_part(study, model, part))
    frames = gather_workprecision(study, model, parts)
    table = advice(frames["reach"], frames["reach_time"])
    shown = table.copy()
    shown["target"] = shown["target"].map(lambda v: f"{v:.0e}")
    shown["rhs_calls"] = shown["rhs_calls"].map(lambda v: "" if v != v else f"{v:,.0f}")
    shown["cpu_ms"] = shown.pop("cpu_seconds_per_case").map(
        lambda v: "" if v != v else f"{v * 1e3:.3g}"
    )
    columns = ["target", "label", "calls_setting", "rhs_calls", "time_setting", "cpu_ms"]
    print(shown[columns].to_string(index=False, na_rep=""))
    for sentence in advice_verdicts(table):
        print(sentence)
    _write(lambda: write_text(table.to_csv(index=False), out))
    print(f"rows written to {out}", file=sys.stderr)


def _run_schema(args: argparse.Namespace) -> None:
    import json

    from piperobot.atomic import write_text
    from piperobot.config import config_schema

    if args.out is not None:
        _checked_out(args.out)  # a read-only folder is named as the other commands name it
    text = json.dumps(config_schema(), indent=2, sort_keys=True) + "\n"
    if args.out is None:
        print(text, end="")
    else:
        _write(lambda: write_text(text, args.out))


COMMANDS: dict[str, Callable[[argparse.Namespace], int | None]] = {
    "simulate": _run_simulate,
    "exact": _run_exact,
    "metrics": _run_metrics,
    "check-config": _run_check_config,
    "compare-metrics": _run_compare_metrics,
    "schema": _run_schema,
    "design": _run_design,
    "advise": _run_advise,
}


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; return the exit status."""
    # A command writes one file and ends: Arrow's default allocator (mimalloc)
    # takes about 0.3 s longer to write a 10^6-sample file the first time in
    # a process than the system's does (the bytes are the same). Set before
    # pyarrow is imported; a value the user set is kept.
    os.environ.setdefault("ARROW_DEFAULT_MEMORY_POOL", "system")
    try:
        # from here Ctrl-C raises, so that a write in progress cleans up after itself
        signal.signal(signal.SIGINT, signal.default_int_handler)
        parser = build_parser()
        try:
            args, unknown = parser.parse_known_args(argv)
        except SystemExit as stop:  # argparse has printed its one line (or --help)
            return int(stop.code or 0)
        if unknown:
            print(
                f"piperobot {args.command}: error: {_unknown(parser, args, unknown)}",
                file=sys.stderr,
            )
            return 2
        try:
            if sys.stdout is None:  # started with stdout closed (>&-)
                raise UsageError("stdout is closed; nothing could be printed")
            _check_suffix(args)
            status = COMMANDS[args.command](args) or 0
            sys.stdout.flush()
            return status
        except UsageError as error:
            print(f"piperobot {args.command}: error: {error}", file=sys.stderr)
            return 2
        except BrokenPipeError:
            raise
        except OSError as error:
            if error.filename is not None:
                raise
            # stdout could not be written (a full device): say so once, and
            # leave nothing buffered for the exit to fail on again
            os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
            print(
                f"piperobot {args.command}: error: cannot write to stdout: {error.strerror}",
                file=sys.stderr,
            )
            return 1
    except KeyboardInterrupt:
        return 130
    except RuntimeError as error:
        # Python 3.11 wraps a KeyboardInterrupt raised while a class is being
        # built (in __set_name__, as a module loads) in a RuntimeError
        if isinstance(error.__cause__, KeyboardInterrupt):
            return 130
        raise
    except BrokenPipeError:  # e.g. `piperobot schema | head`
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 1


if __name__ == "__main__":
    sys.exit(main())
