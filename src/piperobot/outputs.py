"""What the pipeline writes, and where: each output path and figure is named here once.

The Snakefile's rules take their output paths from here, the LaTeX writer
its figure files and labels, the HTML report its figure numbers. Paths are
relative to the working folder; the LaTeX build finds files relative to
:data:`RESULTS`.
"""

from __future__ import annotations

from dataclasses import dataclass

from piperobot.config import PAPER_CASES

RESULTS = "results"
SAMPLES = f"{RESULTS}/simulations/{{case}}.parquet"
METRICS = f"{RESULTS}/metrics/{{case}}.json"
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


def _listed(values: list, limit: int = 8) -> str:
    shown = ", ".join(str(v) for v in values[:limit])
    return shown + (f", ... ({len(values) - limit} more)" if len(values) > limit else "")


def _range(count: int, what: str) -> str:
    """Say which of ``what`` the config makes: ``design chunks 0-3``, one, or none."""
    if count == 0:
        return f"this config makes no {what}"
    if count == 1:
        return f"this config makes {what[:-1]} 0 only"
    return f"this config makes {what} 0-{count - 1}"


def unplanned(
    kind: str,
    value: str,
    cases: list[str],
    drawn: list[str],
    grid_steps: list[int],
    case_chunks: int,
    design_chunks: int,
) -> str | None:
    """Say why a wildcard value of a requested file is outside the config's plan, or None.

    A file named by a case, a grid step or a chunk number the config does not
    make would otherwise be planned as a job of its own (a design chunk past
    the map) or fail inside one (an error figure of a step outside the grid);
    the rules call this while Snakemake plans, before any job runs.

    Parameters
    ----------
    kind : str
        ``"case"`` (a case's samples or metrics), ``"drawn"`` (its figures),
        ``"step"`` (an error figure), ``"chunk"`` (a chunk job of the cases
        without figures) or ``"design"`` (a chunk of the design map).
    value : str
        The wildcard's value.
    cases, drawn : list of str
        Ids of every case and of the cases with figures.
    grid_steps : list of int
        The grid's step sizes (steps per period).
    case_chunks, design_chunks : int
        Number of chunk jobs of the cases without figures and of the design map.
    """
    if kind == "case" and value not in cases:
        return f"no case {value} in this config (its cases: {_listed(cases)})"
    if kind == "drawn" and value not in drawn:
        if value in cases:
            return f"case {value} draws no figures (figures: false)"
        return f"no case {value} with figures in this config (those with: {_listed(drawn)})"
    # a number with leading zeros would name another file than the plan's
    number = int(value) if value.isdigit() and str(int(value)) == value else -1
    if kind == "step" and number not in grid_steps:
        steps = _listed(grid_steps) if grid_steps else "none"
        return f"no step {value} in cases.grid (its steps_per_period: {steps})"
    for name, count, what in (
        ("chunk", case_chunks, "simulate chunks"),
        ("design", design_chunks, "design chunks"),
    ):
        if kind == name and not 0 <= number < count:
            return f"no {what[:-1]} {value}: {_range(count, what)}"
    return None
