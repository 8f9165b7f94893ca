# Everything that is not a rule: config validation, the case list, the
# package files each stage depends on, and the output paths of the rules.
import copy
import os
import re
import sys
from pathlib import Path

SRC = Path(workflow.basedir) / "src"
# this file and every job import the package from this checkout, so that the
# code the rules list as input is the code that runs, whatever else is installed
sys.path.insert(0, str(SRC))
os.environ["PYTHONPATH"] = str(SRC)

from piperobot import outputs  # noqa: E402
from piperobot.config import CASE_PATTERN, ConfigError  # noqa: E402
from piperobot.configfile import (  # noqa: E402
    merge_config,
    read_config_files,
    retype_cli_values,
)
from piperobot.environment import environment_id  # noqa: E402
from piperobot.imports import code_files  # noqa: E402
from piperobot.metrics import case_description  # noqa: E402
from piperobot.plan import NO_TEX_NOTE, TEX_HINT, builds_pdf, listed, load_plan  # noqa: E402


def _config_values():
    """The config of this run, from its files read strictly and merged as Snakemake merges them.

    Snakemake has already parsed the files, by YAML 1.1 (``1e100`` is a
    string there) and keeping the last of two equal keys; the values are
    taken from a strict re-read instead (YAML 1.2 numbers, repeated keys
    refused): the workflow's ``configfile:`` first, then each --configfile,
    then the values given with --config, Snakemake's, with the text of
    nested ones typed by YAML 1.2 (``retype_cli_values``).
    """
    cli = [Path(f) for f in workflow.overwrite_configfiles]
    given = {p.absolute() for p in cli}
    directive = (
        []
        if workflow.config_settings.replace_workflow_config
        else [Path(f) for f in workflow.configfiles if Path(f).absolute() not in given]
    )
    values = read_config_files(dict.fromkeys([*directive, *cli]))
    typed = retype_cli_values(copy.deepcopy(dict(workflow.config_settings.config)))
    return merge_config(values, typed)


def _load_plan():
    """Validate and plan the config of this run; stop with one line per problem."""
    try:
        plan = load_plan(_config_values())
    except ConfigError as error:
        sys.exit("\n".join(f"config error: {line}" for line in str(error).splitlines()))
    if problem := plan.paper_problem():
        sys.exit(f"config error: {problem}")
    return plan


def _check_writable():
    """Stop with one line when a folder of the output folder cannot be written (before any job)."""
    for folder, _, _ in os.walk(OUT):
        if not os.access(folder, os.W_OK | os.X_OK):
            sys.exit(f"piperobot: {folder} is not writable; make it writable or remove it")


# what this config makes (piperobot.plan); each rule takes its slice of it
PLAN = _load_plan()
SETTINGS = PLAN.config
# everything this config makes goes under its output folder (outputs.under)
OUT = SETTINGS.output_dir


def out(paths):
    """``paths`` (a path of piperobot.outputs, or a list or dict of them) in the output folder."""
    return outputs.under(OUT, paths)


# the environment the jobs run in: a rule's parameter, so that a change of it reruns the rule
ENVIRONMENT = environment_id()
if not (workflow.remote_exec or workflow.subprocess_exec):
    _check_writable()
CASES = PLAN.cases
CASE_IDS = list(CASES)
DRAWN = PLAN.drawn
# The cases without figures, a chunk job each (cases.chunk_size of them)
CASE_CHUNKS = PLAN.chunks
# simulate_case and compute_metrics make the files of every case but those of
# the chunks, whose jobs make them (a case outside the config is refused by
# their input function, not left to match no rule)
CHUNKED = PLAN.chunked
NOT_CHUNKED = (
    f"(?!(?:{'|'.join(map(re.escape, CHUNKED))})(?:\\.parquet|\\.json|\\.log)$){CASE_PATTERN}"
    if CHUNKED
    else CASE_PATTERN
)
GRID_CASES = PLAN.grid_cases
TIMED = PLAN.figures.timed
WORKPRECISION_PARTS = SETTINGS.studies.workprecision.parts
STUDY_FIGURE_FILES = out(PLAN.figures.study_files)
FIGURE_NUMBERS = PLAN.figures.numbers
# each sweep's figures, against each of its swept axes (Plan.sweep_figures)
SWEEP_FIGURE_FILES = [
    out(outputs.sweep_figure(sweep.name, x, ext))
    for sweep, x, _ in PLAN.sweep_figures.values()
    for ext in outputs.FIGURE_FORMATS
]


wildcard_constraints:
    case=CASE_PATTERN,
    steps=r"\d+",
    chunk=r"\d+",


def planned(kind, wildcard):
    """An input function that stops the run in one line where a wildcard is outside the plan.

    Snakemake calls it while it plans, before any job runs;
    :meth:`piperobot.plan.Plan.unplanned` says what ``kind`` means.
    """

    def check(wildcards):
        if problem := PLAN.unplanned(kind, wildcards[wildcard]):
            sys.exit(f"piperobot: {problem}")
        return []

    return check


def script_code(script):
    """The package files that ``workflow/scripts/<script>.py`` imports, as rule inputs.

    Found by following the imports (:mod:`piperobot.imports`), so that an
    edit of any module a job runs reruns the job. The paths are relative to
    the working folder where they can be, so that a finished copy of the
    checkout is up to date in its new place.
    """
    here = Path.cwd()
    files = code_files(Path(workflow.basedir) / "workflow" / "scripts" / f"{script}.py", SRC)
    return [os.path.relpath(p, here) if p.is_relative_to(here) else str(p) for p in files]


def case_json(wildcards):
    return CASES[wildcards.case].model_dump_json()


def case_described(wildcards):
    """A case's parameters in one line, for the captions of its figures in the report."""
    return case_description(CASES[wildcards.case])


def report_figure_number(key):
    """The paper's number of a figure (``<case>/<kind>`` or a study figure's name), for the report."""
    return f"Fig. {FIGURE_NUMBERS[key]}" if key in FIGURE_NUMBERS else "not in the paper"


def case_figures(ext):
    """The three figure files of a case in one format, by kind; the PNGs go into the report."""
    paths = {}
    for kind in outputs.FIGURE_KINDS:
        path = out(outputs.case_figure(kind, ext))
        if ext == "png":
            path = report(
                path,
                caption=f"../report/{kind}.rst",
                category="Figures",
                subcategory="{case}",
                labels=lambda wildcards, kind=kind: {
                    "case": wildcards.case,
                    "figure": f"{report_figure_number(f'{wildcards.case}/{kind}')}, "
                    + outputs.FIGURE_TITLES[kind],
                },
            )
        paths[f"{kind}_{ext}"] = path
    return paths


def study_figures(name, key="", **labels):
    """The PDF and the PNG of one study figure (``outputs.STUDY_FIGURES``), named for a rule."""
    figure = next(f for f in outputs.STUDY_FIGURES if f.name == name)
    prefix = f"{key}_" if key else ""

    def report_labels(wildcards):
        # one label: the report (Snakemake 9.27.1) makes a second label with two
        # values into a toggle, and then fails to show a table of two figures
        shown = [f"{label} {text.format(**wildcards)}" for label, text in labels.items()]
        number = report_figure_number(name.format(**wildcards))
        return {"figure": ", ".join([number, *shown])}

    return {
        f"{prefix}pdf": out(outputs.study_figure(name, "pdf")),
        f"{prefix}png": report(
            out(outputs.study_figure(name, "png")),
            caption=f"../report/{figure.report}.rst",
            category="Studies",
            subcategory=figure.group,
            labels=report_labels,
        ),
    }


def sweep_figure_of(wildcards):
    """The sweep, the axis and the panels' axes of a requested sweep figure; stop if unplanned."""
    key = outputs.sweep_key(wildcards.sweep, wildcards.axis)
    if key not in PLAN.sweep_figures:
        made = listed(list(PLAN.sweep_figures)) or "none"
        sys.exit(f"piperobot: no figure {key} in this config (its sweep figures: {made})")
    return PLAN.sweep_figures[key]


def sweep_figures(ext):
    """The file of a sweep's figure against one axis; the PNG goes into the report."""
    path = out(outputs.sweep_figure("{sweep}", "{axis}", ext))
    if ext == "pdf":
        return path
    return report(
        path,
        caption="../report/sweep.rst",
        category="Sweeps",
        subcategory="{sweep}",
        labels=lambda wildcards: {
            "figure": report_figure_number(outputs.sweep_key(wildcards.sweep, wildcards.axis))
            + f", against {wildcards.axis}"
        },
    )


def _builds_pdf():
    """Whether this run builds the PDF (:func:`piperobot.plan.builds_pdf`).

    A job on a cluster node parses this file too, but never builds the PDF
    (a local rule): TeX is looked for only where Snakemake was started.
    """
    if workflow.remote_exec or workflow.subprocess_exec:
        return False
    try:
        builds = builds_pdf(SETTINGS.paper.pdf)
    except ConfigError as error:
        sys.exit(f"config error: {error}")
    if SETTINGS.paper.pdf == "auto" and not builds:
        print(NO_TEX_NOTE, file=sys.stderr)
    return builds


BUILDS_PDF = _builds_pdf()


def build_summary():
    """The last line of a finished build: the PDF (or why there is none), the metrics, the report."""
    if BUILDS_PDF:
        pdf = out(outputs.PAPER_PDF)
    elif SETTINGS.paper.pdf == "never":
        pdf = "no PDF (paper.pdf is never)"
    else:
        pdf = "no PDF (latexmk is not installed)"
    return (
        f"piperobot: done: {pdf}, {out(outputs.METRICS_TABLE)}; the HTML report: "
        f"snakemake --report {out(outputs.REPORT)}"
    )


def stale_line():
    """After a full build, the line about files of the output folder this config no longer makes.

    Only a build of the default target made everything the config makes; a
    build of named files says nothing. Every job of the build's graph counts,
    the ones that were up to date too.
    """
    if {job.rule.name for job in workflow.dag.targetjobs} != {"all"}:
        return ""
    made = {str(path) for job in workflow.dag.jobs for path in [*job.output, *job.log]}
    return outputs.list_stale_files(OUT, made)


def pdf_planned(wildcards):
    """Stop in one line where the PDF is asked for by name but this run builds none.

    Without the PDF, the config's paper cases are not checked against the
    text (``paper: {pdf: never}``), so a PDF made anyway could misname them.
    """
    if not BUILDS_PDF:
        why = (
            "paper.pdf is never"
            if SETTINGS.paper.pdf == "never"
            else f"latexmk is not installed; {TEX_HINT}"
        )
        sys.exit(f"piperobot: this run builds no PDF: {why}")
    return []
