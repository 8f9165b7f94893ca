"""What the pipeline writes, and where: each output path and figure is named here once.

The Snakefile's rules take their output and log paths from here, the LaTeX
writer its figure files and labels, the HTML report its figure numbers.
Paths are relative to the output folder (``output_dir`` of the config,
:data:`RESULTS` by default), where the LaTeX build finds them too; the
rules place them there with :func:`under`.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import overload

from piperobot.config import PAPER_CASES

#: The output folder of a config that names none (``output_dir``).
RESULTS = "results"
SAMPLES = "simulations/{case}.parquet"
METRICS = "metrics/{case}.json"
#: The metrics of every case, one row each (make_tables).
METRICS_TABLE = "metrics.csv"
#: The LaTeX files of make_tables, by output name.
TABLES = {
    name: f"tables/{name}.tex"
    for name in ("tables", "macros", "figures", "appendix", "studyfigures")
}
#: The metrics of the cases that are not a sweep's, as a table the HTML report shows.
METRICS_HTML = "tables/metrics.html"
#: The paper (build_paper).
PAPER_PDF = "paper/main.pdf"
#: The HTML report, where the last line of a build says to make it.
REPORT = "report.html"
#: The files under the output folder that the last full build did not make (listed, never deleted).
STALE_LIST = "logs/stale-files.txt"


@overload
def under(root: str, paths: str) -> str: ...
@overload
def under(root: str, paths: list[str]) -> list[str]: ...
@overload
def under(root: str, paths: dict[str, str]) -> dict[str, str]: ...
def under(root: str, paths: str | list[str] | dict[str, str]) -> str | list[str] | dict[str, str]:
    """Place ``paths`` (a path, or a list or dict of them) under the output folder ``root``."""
    if isinstance(paths, str):
        return f"{root}/{paths}"
    if isinstance(paths, dict):
        return {key: f"{root}/{path}" for key, path in paths.items()}
    return [f"{root}/{path}" for path in paths]


def study_file(study: str, name: str) -> str:
    """Path of a file of a study, ``studies/<study>/<name>``."""
    return f"studies/{study}/{name}"


#: The files each study's rules write, by rule and output name.
STUDY_OUTPUTS = {
    "compute_sensitivity": {
        "ratios": study_file("sensitivity", "ratios.csv"),
        "summary": study_file("sensitivity", "summary.csv"),
        "macros": study_file("sensitivity", "macros.tex"),
    },
    "compute_workprecision_part": {
        "timings": study_file("workprecision", "parts/{part}-timings.parquet"),
        "cost": study_file("workprecision", "parts/{part}.parquet"),
    },
    "compute_workprecision": {
        "timings": study_file("workprecision", "timings.csv"),
        "cost": study_file("workprecision", "cost.csv"),
        "reach": study_file("workprecision", "reach.csv"),
        "search": study_file("workprecision", "search.csv"),
        "startup": study_file("workprecision", "startup.csv"),
        "table": study_file("workprecision", "reach.tex"),
        "macros": study_file("workprecision", "macros.tex"),
    },
    "compute_convergence": {
        "errors": study_file("convergence", "errors.csv"),
        "orders": study_file("convergence", "orders.csv"),
        "table": study_file("convergence", "orders.tex"),
        "macros": study_file("convergence", "macros.tex"),
    },
    "compute_design_chunk": {"chunk": study_file("design", "chunks/{chunk}.parquet")},
    "gather_design": {"table": study_file("design", "design.parquet")},
    "summarise_design": {
        "largest": study_file("design", "largest-errors.csv"),
        "offsets": study_file("design", "switch-offsets.csv"),
        "weak": study_file("design", "weak-advantage.csv"),
        "macros": study_file("design", "macros.tex"),
    },
}


def study_outputs(rule: str, timed: bool = True) -> dict[str, str]:
    """Return the files of a study's rule, by output name (``timings`` only where ``timed``)."""
    return {k: v for k, v in STUDY_OUTPUTS[rule].items() if timed or k != "timings"}


def log(rule: str, job: str = "") -> str:
    """Path of a job's log: ``logs/<rule>.log``, or ``logs/<rule>/<job>.log`` of many."""
    return f"logs/{rule}/{job}.log" if job else f"logs/{rule}.log"


#: The three figures of every case (spec section 7), in the paper's order.
FIGURE_KINDS = ("dynamics", "phase", "force")
#: What each figure of a case shows, in a few words (the report's labels).
FIGURE_TITLES = {"dynamics": "time histories", "phase": "phase planes", "force": "friction force"}
#: Every figure is written in both; the PDFs go into the paper, the PNGs into the report.
FIGURE_FORMATS = ("pdf", "png")


@dataclass(frozen=True)
class StudyFigure:
    """A figure of the studies.

    Attributes
    ----------
    name : str
        File stem under ``figures/studies``; ``{steps}`` in it makes
        one figure per step size of the grid.
    rule : str
        The rule that draws it.
    report : str
        Its caption file in the HTML report, ``workflow/report/<report>.rst``.
    group : str
        Its heading among the studies of the HTML report.
    needs : str
        ``"grid"`` for a figure of the grid's cases, ``"timing"`` for one
        drawn only with ``studies.workprecision.timing``, else empty.
    """

    name: str
    rule: str
    report: str
    group: str
    needs: str = ""

    @property
    def label(self) -> str:
        """LaTeX label of the figure (with ``{steps}`` where the name has it)."""
        return f"fig:{self.name}"


#: The study figures, in the order the paper first cites them.
STUDY_FIGURES = (
    StudyFigure(
        "force-residuals", "plot_force_residuals", "residuals", "Force-law residual", "grid"
    ),
    StudyFigure("errors-n{steps}", "plot_errors", "errors", "Errors in time", "grid"),
    StudyFigure("sensitivity", "plot_sensitivity", "sensitivity", "Step sensitivity"),
    StudyFigure("convergence", "plot_convergence", "convergence", "Convergence"),
    StudyFigure("workprecision", "plot_workprecision", "workprecision", "Work-precision"),
    StudyFigure(
        "workprecision-time",
        "plot_workprecision",
        "workprecision-time",
        "Work-precision",
        "timing",
    ),
    StudyFigure("design-velocity", "plot_design", "design-velocity", "Design map"),
    StudyFigure("design-errors", "plot_design", "design-errors", "Design map"),
    StudyFigure("design-sawtooth", "plot_design", "design-sawtooth", "Design map"),
)


def case_figure(kind: str, ext: str, case: str = "{case}") -> str:
    """Path of one figure of a case (``{case}`` left as a wildcard by default)."""
    return f"figures/{case}/{kind}.{ext}"


def study_figure(name: str, ext: str) -> str:
    """Path of one study figure, by its :attr:`StudyFigure.name`."""
    return f"figures/studies/{name}.{ext}"


def study_figure_names(grid_steps: list[int], has_grid: bool, timed: bool = False) -> list[str]:
    """File stems of every study figure a config makes, in the paper's order.

    ``timed`` says whether the work-precision study measures CPU times.
    """
    names = []
    for figure in STUDY_FIGURES:
        if "{steps}" in figure.name:
            names += [figure.name.format(steps=n) for n in grid_steps]
        elif {"grid": has_grid, "timing": timed}.get(figure.needs, True):
            names.append(figure.name)
    return names


def sweep_figure(sweep: str, axis: str, ext: str) -> str:
    """Path of the figure of a sweep against one axis (``model.omega`` or ``omega``)."""
    return f"figures/sweeps/{sweep}/{axis.removeprefix('model.')}.{ext}"


def sweep_table(sweep: str) -> str:
    """Path of the HTML table of a sweep's cases (parameters and metrics), for the report."""
    return f"tables/sweeps/{sweep}.html"


def sweep_key(sweep: str, axis: str) -> str:
    """Key of a sweep's figure among the figure numbers, ``sweeps/<sweep>/<axis>``."""
    return f"sweeps/{sweep}/{axis.removeprefix('model.')}"


def figure_numbers(
    drawn: list[str], studies: list[str], sweeps: Sequence[str] = ()
) -> dict[str, int]:
    """Give every figure of the paper its number, in one sequence (spec section 7).

    The paper's own four cases come first, in the paper's order, three
    figures each (Figs 1-12); then the study figures, in the order the text
    first cites them; then, three each, the figures of the other cases, in
    config order, and the figures of the sweeps (the paper's appendix).

    Parameters
    ----------
    drawn : list of str
        Ids of the cases that have figures, in config order.
    studies : list of str
        Names of the study figures (:func:`study_figure_names`).
    sweeps : sequence of str
        Keys of the sweeps' figures (:func:`sweep_key`), in config order.

    Returns
    -------
    dict of str to int
        ``"<case id>/<kind>"`` for a case's figure, the name for a study
        figure and the key for a sweep's, to its number.
    """
    paper = [case for case in PAPER_CASES if case in drawn]
    extra = [case for case in drawn if case not in PAPER_CASES]
    keys = [f"{case}/{kind}" for case in paper for kind in FIGURE_KINDS]
    keys += studies
    keys += [f"{case}/{kind}" for case in extra for kind in FIGURE_KINDS]
    keys += sweeps
    return {key: number for number, key in enumerate(keys, start=1)}


def stale_files(root: str, made: set[str]) -> list[str]:
    """Return the files under the output folder ``root`` that are not in ``made``, sorted.

    ``made`` holds every output and log of a full build's jobs (paths as
    the rules spell them); the report and the list of these files are kept
    too. A file of a case no longer in the config, or of a study turned
    off, is what remains.
    """
    keep = {os.path.normpath(path) for path in made} | {
        os.path.normpath(under(root, name)) for name in (REPORT, STALE_LIST)
    }
    found = (os.path.join(folder, name) for folder, _, names in os.walk(root) for name in names)
    return sorted(path for path in map(os.path.normpath, found) if path not in keep)


def list_stale_files(root: str, made: set[str]) -> str:
    """Write the stale files of ``root`` to its :data:`STALE_LIST`; return a line about them.

    Nothing is deleted: the line gives the command that would. Without
    stale files, an old list is removed and the line is empty.
    """
    stale = stale_files(root, made)
    listing = Path(under(root, STALE_LIST))
    if not stale:
        listing.unlink(missing_ok=True)
        return ""
    listing.parent.mkdir(parents=True, exist_ok=True)
    listing.write_text("".join(f"{path}\n" for path in stale))
    files = f"{len(stale)} files" if len(stale) > 1 else "1 file"
    return (
        f"piperobot: {files} under {root}/ not made by this config (cases or studies no "
        f"longer in it), e.g. {stale[0]}; listed in {listing}; "
        f"remove them with: xargs rm -- < {listing}"
    )
