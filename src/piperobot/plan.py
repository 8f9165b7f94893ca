"""What a valid config makes: its cases, chunks, figures with their numbers, and jobs.

:mod:`piperobot.config` says which configs are valid; this module says, once,
what a valid one makes. ``workflow/rules/common.smk`` builds one
:class:`Plan` and gives each rule its slice of it; ``make_tables`` numbers
the figures with the :class:`PaperFigures` it is given; ``check-config``
and the Snakefile refuse the same configs with the same lines
(:func:`load_plan`, :meth:`Plan.paper_problem`, :func:`builds_pdf`).
"""

from __future__ import annotations

import shutil
from dataclasses import dataclass

from piperobot import outputs
from piperobot.config import (
    MAX_JOBS,
    METHODS,
    PAPER_STEPS,
    Case,
    ConfigError,
    PdfMode,
    PipelineConfig,
    case_id,
    load_pipeline_config,
)

#: How to install TeX, for the lines of a run without latexmk.
TEX_HINT = (
    "install TeX with `bash scripts/setup.sh` or `apt-get install latexmk texlive-latex-base "
    "texlive-latex-recommended texlive-latex-extra texlive-science texlive-fonts-recommended "
    "lmodern`"
)
#: The note of a run with ``paper.pdf: auto`` where latexmk is not installed.
NO_TEX_NOTE = f"paper.pdf: latexmk not found, skipping the PDF; {TEX_HINT}"


def builds_pdf(mode: PdfMode) -> bool:
    """Say whether a run started here builds the PDF: the one check for latexmk.

    ``always`` builds it, ``never`` does not, ``auto`` does where latexmk is
    installed (a run that skips it says so with :data:`NO_TEX_NOTE`).

    Raises
    ------
    ConfigError
        Where ``mode`` is ``always`` and latexmk is not installed.
    """
    has_tex = shutil.which("latexmk") is not None
    if mode == "always" and not has_tex:
        raise ConfigError(f"paper.pdf is 'always' but latexmk is not installed; {TEX_HINT}")
    return mode == "always" or (mode == "auto" and has_tex)


@dataclass(frozen=True)
class PaperFigures:
    """The figures of a run and their numbers in the paper.

    The report's labels and ``make_tables`` (which gets these three values
    as its params) number the figures from this alike.

    Attributes
    ----------
    drawn : list of str
        Ids of the cases with figures, in config order.
    grid_steps : list of int
        The grid's step sizes that have cases (an errors figure each).
    timed : bool
        Whether the work-precision study measures CPU times.
    """

    drawn: list[str]
    grid_steps: list[int]
    timed: bool
    sweeps: tuple[str, ...] = ()

    @property
    def has_grid(self) -> bool:
        """Whether the grid has cases (the force-residual figure): exactly when it has steps."""
        return bool(self.grid_steps)

    @property
    def study_names(self) -> list[str]:
        """File stems of the study figures, in the paper's order."""
        return outputs.study_figure_names(self.grid_steps, self.has_grid, self.timed)

    @property
    def study_files(self) -> list[str]:
        """Paths of the study figures, each in every format."""
        return [
            outputs.study_figure(name, ext)
            for name in self.study_names
            for ext in outputs.FIGURE_FORMATS
        ]

    @property
    def numbers(self) -> dict[str, int]:
        """Number of each figure in the paper (:func:`piperobot.outputs.figure_numbers`)."""
        return outputs.figure_numbers(self.drawn, self.study_names, self.sweeps)


def listed(values: list, limit: int = 8) -> str:
    """Join the first ``limit`` values with commas, then say how many more there are."""
    shown = ", ".join(str(v) for v in values[:limit])
    return shown + (f", ... ({len(values) - limit} more)" if len(values) > limit else "")


def _range(count: int, what: str) -> str:
    """Say which of ``what`` the config makes: ``design chunks 0-3``, one, or none."""
    if count == 0:
        return f"this config makes no {what}"
    if count == 1:
        return f"this config makes {what[:-1]} 0 only"
    return f"this config makes {what} 0-{count - 1}"


class Plan:
    """What one valid config makes.

    Parameters
    ----------
    config : PipelineConfig
        The validated config.

    Attributes
    ----------
    config : PipelineConfig
        The config planned.
    cases : dict of str to Case
        Every case by id, in figure order: the grid, then the extra items.
    drawn : list of str
        Ids of the cases with figures: each takes a job to simulate, to
        score and to draw.
    chunks : list of list of str
        Ids of the cases without figures, ``cases.chunk_size`` to a chunk
        job (the batch solver simulates and scores them together).
    grid_steps : list of int
        The grid's step sizes that have cases, each once, in order; none
        without a method (steps and no method make no case).
    grid_cases : list of str
        Ids of the grid's cases.
    design_chunks : int
        Chunk jobs of the design map.
    figures : PaperFigures
        The figures and their numbers in the paper.
    """

    def __init__(self, config: PipelineConfig) -> None:
        self.config = config
        self.cases = config.case_list()
        cases = config.cases
        self.grid_cases = cases.grid_ids()
        figure_flags = (
            [cases.grid.figures] * len(self.grid_cases)
            + [x.figures for x in cases.extra]
            + [sweep.figures for sweep in cases.sweep for _ in range(sweep.size)]
        )
        swept = {i for sweep in cases.sweep if not sweep.figures for i in sweep.ids()}
        # a sweep without figures is summarised by metrics.csv, not by rows of the
        # paper's long tables
        self.tabled = [i for i in self.cases if i not in swept]
        flagged = list(zip(self.cases, figure_flags, strict=True))
        self.drawn = [i for i, drawn in flagged if drawn]
        quiet = [i for i, drawn in flagged if not drawn]
        size = cases.chunk_size
        self.chunks = [quiet[k : k + size] for k in range(0, len(quiet), size)]
        self.grid_steps = (
            list(dict.fromkeys(cases.grid.steps_per_period)) if cases.grid.method else []
        )
        self.design_chunks = config.studies.design.n_chunks
        #: each figure of a sweep by its key: the sweep, the axis drawn against, the panels' axes
        self.sweep_figures = {
            outputs.sweep_key(sweep.name, x): (sweep, x, rest)
            for sweep in cases.sweep
            for x, rest in sweep.figure_axes()
        }
        self.figures = PaperFigures(
            self.drawn,
            self.grid_steps,
            config.studies.workprecision.timing,
            tuple(self.sweep_figures),
        )

    @property
    def chunked(self) -> list[str]:
        """Ids of the cases that the chunk jobs simulate, in order."""
        return [case for ids in self.chunks for case in ids]

    def grid_cases_at(self, steps_per_period: int) -> list[str]:
        """Ids of the grid's cases at one step size (those of its errors figure)."""
        return self.config.cases.grid_ids(steps_per_period)

    def jobs(self, pdf: bool = True) -> dict[str, int]:
        """Jobs of each rule this config makes, counted before Snakemake plans any.

        Parameters
        ----------
        pdf : bool
            Whether the run builds the PDF (:func:`builds_pdf`).

        Returns
        -------
        dict of str to int
            Rule name to its number of jobs, in the order of the rules; a
            rule without jobs is left out. ``snakemake -n`` plans the same
            (``tests/test_pipeline.py`` compares the two).
        """
        table = {
            # a case with figures is simulated, scored and drawn by its own jobs
            "simulate_case": len(self.drawn),
            "compute_metrics": len(self.drawn),
            "plot_case": len(self.drawn),
            # a rule of one job per chunk of the cases without figures
            **{f"simulate_chunk_{k}": 1 for k in range(len(self.chunks))},
            "plot_errors": len(self.grid_steps),
            "plot_force_residuals": int(self.figures.has_grid),
            "compute_sensitivity": 1,
            "plot_sensitivity": 1,
            "compute_workprecision_part": len(self.config.studies.workprecision.parts),
            "compute_workprecision": 1,
            "plot_workprecision": 1,
            "compute_convergence": 1,
            "plot_convergence": 1,
            "compute_design_chunk": self.design_chunks,
            "gather_design": 1,
            "summarise_design": 1,
            "plot_design": 1,
            "plot_sweep": len(self.sweep_figures),
            "make_tables": 1,
            "build_paper": int(pdf),
            "all": 1,
        }
        return {rule: count for rule, count in table.items() if count}

    def job_count(self, pdf: bool = True) -> int:
        """Count the jobs this config makes (:meth:`jobs`)."""
        return sum(self.jobs(pdf).values())

    def unplanned(self, kind: str, value: str) -> str | None:
        """Say why a wildcard value of a requested file is outside this plan, or None.

        A file named by a case, a grid step or a chunk number the config does
        not make would otherwise be planned as a job of its own (a design
        chunk past the map) or fail inside one (an error figure of a step
        outside the grid); the rules call this while Snakemake plans, before
        any job runs.

        Parameters
        ----------
        kind : str
            ``"case"`` (a case's samples or metrics), ``"drawn"`` (its figures),
            ``"step"`` (an error figure), ``"chunk"`` (a chunk job of the cases
            without figures) or ``"design"`` (a chunk of the design map).
        value : str
            The wildcard's value.
        """
        cases = list(self.cases)
        if kind == "case" and value not in self.cases:
            return f"no case {value} in this config (its cases: {listed(cases)})"
        if kind == "drawn" and value not in self.drawn:
            if value in self.cases:
                return f"case {value} draws no figures (figures: false)"
            return (
                f"no case {value} with figures in this config (those with: {listed(self.drawn)})"
            )
        # a number with leading zeros would name another file than the plan's
        number = int(value) if value.isdigit() and str(int(value)) == value else -1
        if kind == "step" and number not in self.grid_steps:
            steps = listed(self.grid_steps) if self.grid_steps else "none"
            return f"no step {value} in cases.grid (its steps_per_period: {steps})"
        for name, count, what in (
            ("chunk", len(self.chunks), "simulate chunks"),
            ("design", self.design_chunks, "design chunks"),
        ):
            if kind == name and not 0 <= number < count:
                return f"no {what[:-1]} {value}: {_range(count, what)}"
        return None

    def paper_problem(self) -> str | None:
        """Why the paper's PDF cannot be built from this config, or None.

        The text discusses the paper's four cases by name and shows their
        figures, so it needs them unless ``paper.pdf`` is ``never``; each must
        also be the case the text describes (:meth:`paper_case_difference`),
        whether it comes from the grid or from an extra item that takes its id.
        The studies must make the numbers the text quotes.
        """
        config = self.config
        if config.paper.pdf == "never":
            return None
        never = "or set paper: {pdf: never}"
        for steps in PAPER_STEPS:
            for method in METHODS:
                name = case_id(steps, method)
                if name not in self.cases:
                    return (
                        f"paper.pdf: the paper's text needs case {name} (steps_per_period "
                        f"{steps}, method {method}, in cases.grid or cases.extra); add it {never}"
                    )
                if name not in self.drawn:
                    return (
                        f"paper.pdf: the paper's text shows the figures of case {name}; "
                        f"set figures: true for it {never}"
                    )
                if difference := self.paper_case_difference(self.cases[name], steps, method):
                    return (
                        f"paper.pdf: case {name} is one of the paper's four, but its "
                        f"{difference}; give it another name (name: ...) {never}"
                    )
        for study in ("convergence", "design"):
            methods = getattr(config.studies, study).method
            if set(methods) != {"conventional", "improved"}:
                return (
                    f"paper.pdf: the paper's text compares both methods in studies.{study}; "
                    f"set studies.{study}.method: [conventional, improved] {never}"
                )
        design = config.studies.design
        if set(design.forcing) != {"constant", "unbalance"}:
            return (
                "paper.pdf: the paper's text compares both forcings of studies.design; set "
                f"studies.design.forcing: [constant, unbalance] {never}"
            )
        if missing := [n for n in PAPER_STEPS if n not in design.steps_per_period]:
            return (
                "paper.pdf: the paper's text quotes the design map at steps_per_period "
                f"{' and '.join(map(str, PAPER_STEPS))}; add {', '.join(map(str, missing))} to "
                f"studies.design.steps_per_period {never}"
            )
        span = config.studies.sensitivity.steps_per_period
        if not span.start <= min(PAPER_STEPS) <= max(PAPER_STEPS) <= span.stop:
            return (
                "paper.pdf: the paper's text places the steps 2 pi/40 and 2 pi/80 in "
                f"studies.sensitivity; let its steps_per_period span 40 to 80 {never}"
            )
        return None

    def paper_case_difference(self, case: Case, steps: int, method: str) -> str | None:
        """Say how ``case`` differs from the paper case the text describes, or None.

        The text gives its four cases the config's ``model`` (one model for
        all), the step ``2 pi / steps`` by steps per period, the method and
        the duration of ``simulation.periods``; the result names the first
        field that differs, with both values.
        """
        config = self.config
        for field, value in case.model:
            if value != (wanted := getattr(config.model, field)):
                return f"model.{field} is {value!r}, not the config's {wanted!r}"
        if case.steps_per_period != steps:
            given = f"T {case.T:g}" if case.steps_per_period is None else case.steps_per_period
            return f"step is {given}, not steps_per_period {steps}"
        if case.method != method:
            return f"method is {case.method}, not {method}"
        if case.periods != config.simulation.periods:
            return (
                f"periods is {case.periods!r}, not simulation.periods "
                f"{config.simulation.periods!r}"
            )
        return None


def load_plan(values: dict) -> Plan:
    """Validate a parsed ``config.yaml`` (or a merge of several) and plan it.

    Snakemake plans every job before the first runs, so a config of more
    than :data:`~piperobot.config.MAX_JOBS` jobs is refused here, counted
    with the PDF so that a config is valid on every machine or on none.

    Raises
    ------
    ConfigError
        With one line per problem, each starting with the full key path.
    """
    plan = Plan(load_pipeline_config(values))
    if (jobs := plan.job_count()) > MAX_JOBS:
        raise ConfigError(
            f"the config makes about {jobs:,} jobs, over the limit of {MAX_JOBS:,}; use "
            "fewer cases or figures, or a larger cases.chunk_size or studies.design.chunk_size"
        )
    return plan
