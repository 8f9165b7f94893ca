"""What the pipeline writes, and where: each output path and figure is named here once.

The Snakefile's rules take their output and log paths from here, the LaTeX
writer its figure files and labels, the HTML report its figure numbers.
Paths are relative to the working folder; the LaTeX build finds files
relative to :data:`RESULTS`.
"""

from __future__ import annotations

from dataclasses import dataclass

from piperobot.config import PAPER_CASES

RESULTS = "results"
SAMPLES = f"{RESULTS}/simulations/{{case}}.parquet"
METRICS = f"{RESULTS}/metrics/{{case}}.json"
#: The metrics of every case, one row each (make_tables).
METRICS_TABLE = f"{RESULTS}/metrics.csv"
#: The LaTeX files of make_tables, by output name.
TABLES = {
    name: f"{RESULTS}/tables/{name}.tex"
    for name in ("tables", "macros", "figures", "appendix", "studyfigures")
}
#: The paper (build_paper).
PAPER_PDF = f"{RESULTS}/paper/main.pdf"


def study_file(study: str, name: str) -> str:
    """Path of a file of a study, ``results/studies/<study>/<name>``."""
    return f"{RESULTS}/studies/{study}/{name}"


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
    """Path of a job's log: ``results/logs/<rule>.log``, or ``<rule>/<job>.log`` of many."""
    return f"{RESULTS}/logs/{rule}/{job}.log" if job else f"{RESULTS}/logs/{rule}.log"


#: The three figures of every case (spec section 7), in the paper's order.
FIGURE_KINDS = ("dynamics", "phase", "force")
#: Every figure is written in both; the PDFs go into the paper, the PNGs into the report.
FIGURE_FORMATS = ("pdf", "png")


@dataclass(frozen=True)
class StudyFigure:
    """A figure of the studies.

    Attributes
    ----------
    name : str
        File stem under ``results/figures/studies``; ``{steps}`` in it makes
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
    return f"{RESULTS}/figures/{case}/{kind}.{ext}"


def study_figure(name: str, ext: str) -> str:
    """Path of one study figure, by its :attr:`StudyFigure.name`."""
    return f"{RESULTS}/figures/studies/{name}.{ext}"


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


def figure_numbers(drawn: list[str], studies: list[str]) -> dict[str, int]:
    """Give every figure of the paper its number, in one sequence (spec section 7).

    The paper's own four cases come first, in the paper's order, three
    figures each (Figs 1-12); then the study figures, in the order the text
    first cites them; then, three each, the figures of the other cases, in
    config order (the paper's appendix).

    Parameters
    ----------
    drawn : list of str
        Ids of the cases that have figures, in config order.
    studies : list of str
        Names of the study figures (:func:`study_figure_names`).

    Returns
    -------
    dict of str to int
        ``"<case id>/<kind>"`` for a case's figure and the name for a study
        figure, to its number.
    """
    paper = [case for case in PAPER_CASES if case in drawn]
    extra = [case for case in drawn if case not in PAPER_CASES]
    keys = [f"{case}/{kind}" for case in paper for kind in FIGURE_KINDS]
    keys += studies
    keys += [f"{case}/{kind}" for case in extra for kind in FIGURE_KINDS]
    return {key: number for number, key in enumerate(keys, start=1)}


def in_results(path: str) -> str:
    """``path`` relative to :data:`RESULTS`, as the LaTeX build finds it."""
    return path.removeprefix(f"{RESULTS}/")
