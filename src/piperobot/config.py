"""Validated descriptions of the model, of one case, and of the whole ``config.yaml``.

This module is the one place that knows which inputs are admissible: the
physical ranges of the model (w > 0, h1, h2 >= 0, T > 0, a positive
duration, f any real number), the case list of the pipeline, the studies
and the paper settings. Every model forbids unknown keys, so a typo such as
``omgea`` is an error rather than a silently ignored value; types are strict
(``true`` is not a number and ``'40'`` is not an integer) and every float
must be finite. :mod:`piperobot.config_errors` turns pydantic's errors into
the lines a user reads.

Work is bounded before it starts, by limits that are the same on every
machine (so a config is valid everywhere or nowhere):

- :data:`MAX_STEPS` full steps per case, counted as the loops take them
  (:func:`piperobot.numerics.stepping.full_steps`). A sample takes about 70
  bytes at the peak of a case (32 in the loop's four ``array('d')`` buffers,
  the rest in the columns built from them), and the improved method can add
  one sample per step, so a case needs at most about 0.3 GB. The bound also
  keeps T far above the rounding unit of t (T >= t_end / MAX_STEPS), so
  t + T == t cannot happen.
- :data:`MAX_PERIODS` excitation periods per run: the exact solution locates
  its two switches per period one by one.
- :data:`MAX_SAMPLES` samples of the exact solution written by one run.
- :data:`MAX_MAGNITUDE` on |f|, |x0|, |v0|, h1, h2, w and 1/w: beyond it the
  state overflows for any step. A run that still produces a non-finite value
  stops with an error that names the case.
"""

from __future__ import annotations

import itertools
import math
import re
from typing import Annotated, Any, Literal, get_args

from pydantic import (
    AfterValidator,
    BaseModel,
    ConfigDict,
    Field,
    ValidationError,
    field_validator,
    model_validator,
)

from piperobot.config_errors import format_validation_error
from piperobot.numerics.stepping import full_steps

Method = Literal["conventional", "improved"]
PdfMode = Literal["auto", "always", "never"]
#: How the design map's force amplitude depends on omega: fixed, or f * omega^2.
Forcing = Literal["constant", "unbalance"]
#: How the design map spaces its frequencies: evenly in log(omega), or in omega.
Spacing = Literal["log", "linear"]

#: Full steps one case may take (see the module docstring).
MAX_STEPS = 2_000_000
#: Excitation periods one run may span.
MAX_PERIODS = 100_000
#: Samples of the exact solution one run may write (57 bytes each on disk).
MAX_SAMPLES = 4_000_000
#: Largest magnitude of a model parameter, and of 1/omega.
MAX_MAGNITUDE = 1e100
#: Largest friction per radian of forcing, h1/omega and h2/omega. Where it is
#: larger the velocity settles in less than the rounding of t, and the
#: switches of the exact solution cannot be told apart (measured: none of
#: 1,000 random models up to 1e12 fails; at 1e30 and above many do).
MAX_DAMPING = 1e12
#: Jobs one config may make: Snakemake plans them all before the first runs
#: (measured: about 2 ms and 40 kB each, so 40,000 take about 80 s and 1.6 GB).
#: :func:`piperobot.plan.load_plan` counts them and refuses the config.
MAX_JOBS = 40_000
#: Cases of the pipeline (each a few jobs) and points of the design map.
MAX_CASES = 10_000
#: Panels of one figure of a sweep (the combinations of its other swept axes).
MAX_SWEEP_PANELS = 12
MAX_DESIGN_POINTS = 10_000_000
#: Numerical cases one design job advances together (about 300 bytes each).
MAX_BATCH_CASES = 1_000_000

METHODS: tuple[Method, ...] = get_args(Method)
#: The step sizes (steps per period) of the paper's four cases, each with both methods.
PAPER_STEPS = (40, 80)


def case_id(steps_per_period: int, method: str) -> str:
    """Id of the case with this step and method, unless it is named: ``n40-improved``."""
    return f"n{steps_per_period}-{method}"


#: The cases the paper's text discusses by name (spec section 7).
PAPER_CASES = tuple(case_id(n, m) for n in PAPER_STEPS for m in METHODS)

FiniteFloat = Annotated[float, Field(allow_inf_nan=False, ge=-MAX_MAGNITUDE, le=MAX_MAGNITUDE)]
PositiveFloat = Annotated[float, Field(gt=0, allow_inf_nan=False, le=MAX_MAGNITUDE)]
NonNegativeFloat = Annotated[float, Field(ge=0, allow_inf_nan=False, le=MAX_MAGNITUDE)]
Frequency = Annotated[float, Field(ge=1 / MAX_MAGNITUDE, le=MAX_MAGNITUDE, allow_inf_nan=False)]
StepsPerPeriod = Annotated[int, Field(gt=0, le=MAX_STEPS)]
Periods = Annotated[float, Field(gt=0, le=MAX_PERIODS, allow_inf_nan=False)]
#: What a case id may be (the pipeline's ``case`` wildcard takes it too).
CASE_PATTERN = r"[A-Za-z0-9][A-Za-z0-9_.-]*"
CaseName = Annotated[str, Field(pattern=f"^{CASE_PATTERN}$", max_length=64)]
#: Snakemake refuses a wildcard value that ends in 20 repeats of a substring.
_PERIODIC_SUFFIX = re.compile(r"(.+?)\1{19,}$")


def _distinct(values: list) -> list:
    """Refuse a list that names a value twice (a study's rows would repeat)."""
    repeated = list(dict.fromkeys(v for v in values if values.count(v) > 1))
    if repeated:
        shown = ", ".join(str(v) for v in repeated)
        raise ValueError(f"{shown} given more than once; give each value once")
    return values


class StrictModel(BaseModel):
    """Base class: unknown keys are rejected, types are strict, values are frozen."""

    model_config = ConfigDict(extra="forbid", frozen=True, validate_default=True, strict=True)


class ModelParams(StrictModel):
    """Parameters of eq (1)-(2) and the initial state.

    Attributes
    ----------
    omega : float
        Excitation frequency w > 0 (rad per unit time).
    f : float
        Excitation amplitude; any finite real number.
    h1, h2 : float
        Friction coefficients (>= 0); 2*h2 acts while the velocity is positive,
        2*h1 otherwise.
    x0, v0 : float
        Initial displacement and velocity.
    """

    omega: Frequency = 1.0
    f: FiniteFloat = 1.0
    h1: NonNegativeFloat = 1.0
    h2: NonNegativeFloat = 0.1
    x0: FiniteFloat = 0.0
    v0: FiniteFloat = 0.0

    @model_validator(mode="after")
    def _resolvable(self) -> ModelParams:
        damping = max(self.h1, self.h2) / self.omega
        if damping > MAX_DAMPING:
            raise ValueError(
                f"h1/omega and h2/omega must be at most {MAX_DAMPING:g} (got {damping:.6g}): "
                "beyond it a phase lasts less than the rounding of t"
            )
        return self

    @property
    def period(self) -> float:
        """Excitation period 2*pi/omega."""
        return 2.0 * math.pi / self.omega


def _check_one_time_step(steps_per_period: int | None, T: float | None) -> None:
    if (steps_per_period is None) == (T is None):
        raise ValueError(
            "give exactly one of steps_per_period (a positive integer) or T (a positive time step)"
        )


def _count(n: float) -> str:
    """Show a count in a message: 1,234,567 up to 10^15, then 6.3e+300 (not its 300 digits)."""
    return f"{n:,}" if n <= 1e15 else f"{n:.2g}"


class Case(StrictModel):
    """One simulation: model, time step, friction method and duration.

    Give exactly one of ``steps_per_period`` (T = period / steps_per_period)
    or ``T`` (the time step itself). Newmark's average-acceleration scheme is
    the integrator (spec section 2).
    """

    model: ModelParams = ModelParams()
    steps_per_period: StepsPerPeriod | None = None
    T: PositiveFloat | None = None
    method: Method = "improved"
    periods: Periods = 10.0

    @model_validator(mode="after")
    def _bounded(self) -> Case:
        _check_one_time_step(self.steps_per_period, self.T)
        if not (self.t_end > 0.0 and self.time_step > 0.0):
            raise ValueError(
                "periods x 2 pi/omega (or the time step) is below the smallest float; "
                "use more periods or a lower omega"
            )
        steps = full_steps(self.t_end, self.time_step)
        if steps > MAX_STEPS:
            shown = _count(steps) if math.isfinite(steps) else "more than 1e308"
            raise ValueError(
                f"{shown} time steps exceed the limit of {MAX_STEPS:,} per case; "
                "use a larger time step or fewer periods"
            )
        return self

    @property
    def time_step(self) -> float:
        """The time step T."""
        if self.T is not None:
            return self.T
        assert self.steps_per_period is not None  # one of the two is given
        return self.model.period / self.steps_per_period

    @property
    def t_end(self) -> float:
        """End time: periods * 2*pi/omega."""
        return self.periods * self.model.period


class ExactRun(StrictModel):
    """The exact solution of a model sampled on a uniform grid over ``periods``."""

    model: ModelParams = ModelParams()
    periods: Periods = 10.0
    points_per_period: Annotated[int, Field(ge=2, le=MAX_SAMPLES)] = 400

    @model_validator(mode="after")
    def _bounded(self) -> ExactRun:
        samples = math.ceil(self.periods * self.points_per_period)
        if samples > MAX_SAMPLES:
            raise ValueError(
                f"{samples} samples (periods x points_per_period) exceed the limit of "
                f"{MAX_SAMPLES}; use fewer periods or points per period"
            )
        return self

    @property
    def t_end(self) -> float:
        """End time: periods * 2*pi/omega."""
        return self.periods * self.model.period


class SimulationSettings(StrictModel):
    """Settings shared by every case: the duration in excitation periods."""

    periods: Periods = 10.0


class ModelOverrides(StrictModel):
    """Model values that one extra case changes; unset ones are inherited."""

    omega: Frequency | None = None
    f: FiniteFloat | None = None
    h1: NonNegativeFloat | None = None
    h2: NonNegativeFloat | None = None
    x0: FiniteFloat | None = None
    v0: FiniteFloat | None = None


class SimulationOverrides(StrictModel):
    """Simulation settings that one extra case changes."""

    periods: Periods | None = None


class Grid(StrictModel):
    """Every combination of step size and method; step sizes vary slowest."""

    steps_per_period: list[StepsPerPeriod] = [40, 80]
    method: list[Method] = ["conventional", "improved"]
    figures: bool = True


class ExtraCase(StrictModel):
    """One case beyond the grid, with optional name and overrides."""

    name: CaseName | None = None
    steps_per_period: StepsPerPeriod | None = None
    T: PositiveFloat | None = None
    method: Method
    model: ModelOverrides = ModelOverrides()
    simulation: SimulationOverrides = SimulationOverrides()
    figures: bool = True

    @model_validator(mode="after")
    def _one_time_step(self) -> ExtraCase:
        _check_one_time_step(self.steps_per_period, self.T)
        if self.T is not None and self.name is None:
            raise ValueError("a case given by T needs a name (letters, digits, '_', '-', '.')")
        if self.name is not None and (repeat := _PERIODIC_SUFFIX.search(self.name)):
            raise ValueError(
                f"name ends in 20 or more repeats of {repeat.group(1)!r}, which Snakemake "
                "refuses as a periodic wildcard; choose another name"
            )
        return self


class SweepRange(StrictModel):
    """``num`` values from ``start`` to ``stop``, both included, evenly or in log spacing."""

    start: FiniteFloat
    stop: FiniteFloat
    num: Annotated[int, Field(ge=1, le=MAX_CASES)]
    spacing: Spacing = "linear"

    @model_validator(mode="after")
    def _ordered(self) -> SweepRange:
        if self.num > 1 and self.stop == self.start:
            raise ValueError(f"start and stop are both {self.start}: num must be 1")
        if self.spacing == "log" and min(self.start, self.stop) <= 0:
            raise ValueError("spacing log needs start and stop above 0")
        return self

    def values(self) -> list[float]:
        """Return the range's values, ``start`` first."""
        if self.num == 1:
            return [self.start]
        if self.spacing == "log":
            ratio = math.log(self.stop / self.start)
            return [self.start * math.exp(ratio * k / (self.num - 1)) for k in range(self.num)]
        width = self.stop - self.start
        return [self.start + width * k / (self.num - 1) for k in range(self.num)]


#: A swept number: one value, a list of values, or a range.
SweepNumbers = FiniteFloat | list[FiniteFloat] | SweepRange


def _sweep_values(value: SweepNumbers | int | list | str | None) -> list | None:
    """Return the values of one axis of a sweep (None where the axis is not given)."""
    if value is None:
        return None
    if isinstance(value, SweepRange):
        return value.values()
    return list(value) if isinstance(value, list) else [value]


class ModelSweep(StrictModel):
    """The model values a sweep sets: each a number, a list or a range; unset ones inherited."""

    omega: SweepNumbers | None = None
    f: SweepNumbers | None = None
    h1: SweepNumbers | None = None
    h2: SweepNumbers | None = None
    x0: SweepNumbers | None = None
    v0: SweepNumbers | None = None


class Sweep(StrictModel):
    """A product of cases: every combination of the values of its axes, named ``<name>-0000`` on.

    Axes, slowest first: the model's values (in the order omega, f, h1, h2,
    x0, v0), ``steps_per_period`` or ``T``, ``method``, ``periods``. A sweep's
    cases have no figures unless ``figures: true``, so that they run in the
    chunk jobs.
    """

    name: CaseName
    model: ModelSweep = ModelSweep()
    steps_per_period: StepsPerPeriod | list[StepsPerPeriod] | None = None
    T: SweepNumbers | None = None
    method: Method | list[Method] = ["conventional", "improved"]
    periods: SweepNumbers | None = None
    figures: bool = False

    @model_validator(mode="after")
    def _bounded(self) -> Sweep:
        _check_one_time_step(
            None if self.steps_per_period is None else 1, None if self.T is None else 1.0
        )
        if any(len(values) == 0 for _, values in self.axes()):
            empty = next(name for name, values in self.axes() if not values)
            raise ValueError(f"{empty}: give at least one value")
        if (size := self.size) > MAX_CASES:
            product = " x ".join(str(len(v)) for _, v in self.axes())
            raise ValueError(
                f"{product} = {size:,} cases exceed the limit of {MAX_CASES:,}; sweep fewer values"
            )
        if (candidates := self._figure_candidates()) and not self.figure_axes():
            x, rest, count = min(candidates, key=lambda c: c[2])
            lengths = {name: len(values) for name, values in self.axes()}
            product = " x ".join(f"{name} {lengths[name]}" for name in rest)
            raise ValueError(
                f"each figure of it would need more than {MAX_SWEEP_PANELS} panels (the fewest, "
                f"against {x}: {count}, {product}); fix one of {', '.join(rest)} to one value, "
                "or sweep it in a sweep of its own"
            )
        return self

    @property
    def step_axis(self) -> str:
        """The axis of the time step: ``steps_per_period``, or ``T`` where the sweep gives T."""
        return "steps_per_period" if self.steps_per_period is not None else "T"

    def log_axis(self, axis: str) -> bool:
        """Whether the sweep's figures draw ``axis`` on a log scale: a time step, a log range."""
        if axis in ("steps_per_period", "T"):
            return True
        owner = self.model if axis.startswith("model.") else self
        value = getattr(owner, axis.removeprefix("model."))
        return isinstance(value, SweepRange) and value.spacing == "log"

    def _figure_candidates(self) -> list[tuple[str, list[str], int]]:
        """Each swept axis but the method, the other axes that would be panels, and their count."""
        lengths = {name: len(values) for name, values in self.axes()}
        swept = [name for name, n in lengths.items() if n > 1 and name != "method"]
        found = []
        for x in swept:
            rest = [name for name in swept if name not in (x, self.step_axis)]
            found.append((x, rest, math.prod(lengths[name] for name in rest)))
        return found

    def figure_axes(self) -> list[tuple[str, list[str]]]:
        """Return the sweep's figures: the axis each is drawn against, the axes of its panels.

        Every swept axis of more than one value but the method is the
        horizontal axis of a figure whose series are the methods and the
        time steps (unless the time step is its axis) and whose panels are
        the combinations of the other swept axes' values, where those are
        at most :data:`MAX_SWEEP_PANELS`.
        """
        return [
            (x, rest) for x, rest, count in self._figure_candidates() if count <= MAX_SWEEP_PANELS
        ]

    def axes(self) -> list[tuple[str, list]]:
        """Return the swept axes, slowest first, with their values (one-value axes too)."""
        found = [
            (f"model.{name}", values)
            for name in ModelSweep.model_fields
            if (values := _sweep_values(getattr(self.model, name))) is not None
        ]
        found.append((self.step_axis, _sweep_values(getattr(self, self.step_axis)) or []))
        found.append(("method", _sweep_values(self.method) or []))
        if self.periods is not None:
            found.append(("periods", _sweep_values(self.periods) or []))
        return found

    @property
    def size(self) -> int:
        """Number of cases of the sweep (the product of its axes' lengths)."""
        return math.prod(len(values) for _, values in self.axes())

    def ids(self) -> list[str]:
        """Case ids: the name and a zero-padded index, ``omega-scan-0007``."""
        width = max(4, len(str(self.size - 1)))
        return [f"{self.name}-{k:0{width}d}" for k in range(self.size)]

    def points(self) -> list[dict[str, Any]]:
        """Each case's values by axis name (``model.omega``, ``method`` ...), in id order."""
        names = [name for name, _ in self.axes()]
        return [
            dict(zip(names, combo, strict=True))
            for combo in itertools.product(*(values for _, values in self.axes()))
        ]


class CaseList(StrictModel):
    """The cases of a pipeline run: a grid, then extra items.

    The cases without figures are simulated and scored ``chunk_size`` at a
    time, in one job per chunk on the batch solver; the cases with figures
    take a job each to simulate, to score and to draw.
    """

    grid: Grid = Grid()
    extra: list[ExtraCase] = []
    sweep: list[Sweep] = []
    chunk_size: Annotated[int, Field(ge=1, le=MAX_CASES)] = 50

    @model_validator(mode="after")
    def _unique_ids(self) -> CaseList:
        # sizes first: a sweep's ids are not listed before the total is known to fit
        total = len(self.grid_ids()) + len(self.extra) + sum(x.size for x in self.sweep)
        if not total:
            raise ValueError("none given; add cases.grid values or cases.extra items")
        if total > MAX_CASES:
            raise ValueError(f"{total:,} cases exceed the limit of {MAX_CASES:,}")
        sources: dict[str, str] = {}
        for case, source in zip(self.ids(), self.sources(), strict=True):
            if case in sources:
                first = sources[case]
                hint = (
                    f"; give {source} a name:"
                    if source.startswith("cases.extra") and not first.startswith("cases.sweep")
                    else ""
                )
                raise ValueError(f"case id {case} is both {first} and {source}{hint}")
            sources[case] = source
        return self

    def ids(self) -> list[str]:
        """Case ids in figure order: ``n<steps>-<method>``, the item's name, the sweeps' ids."""
        extra = [x.name or case_id(x.steps_per_period or 0, x.method) for x in self.extra]
        return self.grid_ids() + extra + [i for sweep in self.sweep for i in sweep.ids()]

    def sources(self) -> list[str]:
        """Where each id of :meth:`ids` comes from, as a key path of the config."""
        grid = [
            f"cases.grid (steps_per_period {n}, method {m})"
            for n in self.grid.steps_per_period
            for m in self.grid.method
        ]
        extra = [f"cases.extra[{k}]" for k in range(len(self.extra))]
        swept = [
            f"cases.sweep[{k}] ({sweep.name})"
            for k, sweep in enumerate(self.sweep)
            for _ in range(sweep.size)
        ]
        return grid + extra + swept

    def grid_ids(self, steps_per_period: int | None = None) -> list[str]:
        """Ids of the grid's cases, in order; only those of one step size if given."""
        return [
            case_id(n, m)
            for n in self.grid.steps_per_period
            for m in self.grid.method
            if steps_per_period in (None, n)
        ]


class PaperSettings(StrictModel):
    """Whether to compile the PDF: ``auto`` when latexmk is installed."""

    pdf: PdfMode = "auto"


class ConvergenceStudy(StrictModel):
    """Errors against the exact solution over a ladder of step sizes (spec section 9).

    The observed order of a metric is the least-squares slope of log(error)
    against log(T) over the step sizes with at least ``fit_from`` steps per
    period.
    """

    steps_per_period: list[StepsPerPeriod] = [20, 40, 80, 160, 320, 640, 1280, 2560, 5120]
    method: list[Method] = ["conventional", "improved"]
    periods: Periods = 10.0
    fit_from: Annotated[int, Field(gt=0)] = 160

    _distinct_values = field_validator("steps_per_period", "method")(_distinct)

    @model_validator(mode="after")
    def _fit_has_points(self) -> ConvergenceStudy:
        fitted = {n for n in self.steps_per_period if n >= self.fit_from}
        if len(fitted) < 2:
            raise ValueError(
                f"at least two distinct steps_per_period >= fit_from ({self.fit_from}) "
                "are needed to fit an order"
            )
        if not self.method:
            raise ValueError("method: give at least one method")
        Case(steps_per_period=max(self.steps_per_period), periods=self.periods)
        return self


class OmegaRange(StrictModel):
    """``num`` frequencies from ``start`` to ``stop``, both included.

    ``spacing: log`` (the default) spaces them evenly in log(omega), as the
    figures draw them; ``linear`` evenly in omega.
    """

    start: Frequency = 0.1
    stop: Frequency = 5.0
    num: Annotated[int, Field(ge=1, le=MAX_DESIGN_POINTS)] = 400
    spacing: Spacing = "log"

    @model_validator(mode="after")
    def _ordered(self) -> OmegaRange:
        if self.stop < self.start:
            raise ValueError(f"stop ({self.stop}) must not be below start ({self.start})")
        if self.stop == self.start and self.num > 1:
            raise ValueError(
                f"start and stop are both {self.start}: num must be 1 (got {self.num})"
            )
        return self


HRatio = Annotated[float, Field(ge=0.0, lt=1.0, allow_inf_nan=False)]


class DesignStudy(StrictModel):
    """Steady drift over frequency and friction asymmetry (spec section 9).

    Each point (omega, h_ratio) takes h1 and f from the model and
    h2 = h_ratio * h1; ``chunk_size`` points make one job. Each ``forcing``
    gives the map its own rows: ``constant`` keeps the model's f at every
    omega, ``unbalance`` uses f * omega^2 (an unbalanced rotor's force).
    """

    omega: OmegaRange = OmegaRange()
    h_ratio: list[HRatio] = [0.05, 0.1, 0.2, 0.5]
    steps_per_period: list[StepsPerPeriod] = [40, 80]
    method: list[Method] = ["conventional", "improved"]
    forcing: list[Forcing] = ["constant", "unbalance"]
    periods: Annotated[int, Field(ge=1, le=MAX_PERIODS)] = 100
    chunk_size: Annotated[int, Field(ge=1)] = 2000

    _distinct_values = field_validator("h_ratio", "steps_per_period", "method", "forcing")(
        _distinct
    )

    @model_validator(mode="after")
    def _bounded(self) -> DesignStudy:
        if not (self.h_ratio and self.steps_per_period and self.method and self.forcing):
            raise ValueError(
                "h_ratio, steps_per_period, method and forcing need one value each at least"
            )
        points = self.omega.num * len(self.h_ratio)
        if points > MAX_DESIGN_POINTS:
            raise ValueError(f"{points} points exceed the limit of {MAX_DESIGN_POINTS}")
        steps = self.periods * max(self.steps_per_period)
        if steps > MAX_STEPS:
            raise ValueError(
                f"periods x steps_per_period = {steps:,} time steps exceed the limit of "
                f"{MAX_STEPS:,} per case"
            )
        # with v0 = 0 the unbalance rows are scaled from the constant ones; the
        # bound counts both as runs, as they are where v0 is not zero
        batch = (
            min(self.chunk_size, points)
            * len(self.steps_per_period)
            * len(self.method)
            * len(self.forcing)
        )
        if batch > MAX_BATCH_CASES:
            raise ValueError(
                f"a chunk of {min(self.chunk_size, points)} points makes {batch} cases, over "
                f"the limit of {MAX_BATCH_CASES} per job; lower chunk_size"
            )
        return self

    def damping_problem(self, model: ModelParams) -> str | None:
        """Say why the map's points with this model would break :data:`MAX_DAMPING`, or None.

        The worst point has the lowest omega and h2 = h_ratio h1 <= h1.
        """
        damping = model.h1 / self.omega.start
        if damping <= MAX_DAMPING:
            return None
        return (
            f"h1/omega at the lowest omega of the map is {damping:.6g}, over the limit of "
            f"{MAX_DAMPING:g}; raise omega.start or lower h1"
        )

    @property
    def n_points(self) -> int:
        """Number of (omega, h_ratio) points."""
        return self.omega.num * len(self.h_ratio)

    @property
    def n_chunks(self) -> int:
        """Number of chunk jobs."""
        return math.ceil(self.n_points / self.chunk_size)


class SensitivityStudy(StrictModel):
    """Conventional/improved ratios of the error metrics over many step sizes (spec section 10).

    Every integer steps_per_period from ``steps_per_period.start`` to
    ``steps_per_period.stop`` (grids commensurate with the forcing), and
    ``incommensurate`` non-integer ones spaced logarithmically strictly inside
    that range, each run with both methods over ``periods`` periods of the
    config's model. The methods are not an option: the study is their ratio.
    """

    class StepRange(StrictModel):
        """Integer steps per period from ``start`` to ``stop``, both included."""

        start: Annotated[int, Field(ge=2, le=MAX_STEPS)] = 30
        stop: Annotated[int, Field(ge=2, le=MAX_STEPS)] = 160

        @model_validator(mode="after")
        def _ordered(self) -> SensitivityStudy.StepRange:
            if not self.start < self.stop:
                raise ValueError(f"start ({self.start}) must be below stop ({self.stop})")
            return self

    steps_per_period: StepRange = StepRange()
    incommensurate: Annotated[int, Field(ge=0, le=MAX_CASES)] = 50
    # more than one period, so that the settled residual (force_error_later) exists
    periods: Annotated[float, Field(gt=1, le=MAX_PERIODS, allow_inf_nan=False)] = 10.0

    @model_validator(mode="after")
    def _bounded(self) -> SensitivityStudy:
        start, stop = self.steps_per_period.start, self.steps_per_period.stop
        Case(steps_per_period=stop, periods=self.periods)
        # the batch solver keeps every sample of every case in memory, so the
        # whole study gets the memory bound of one case; this over-counts the
        # non-integer steps as if each had ``stop`` steps per period
        per_period = (start + stop) * (stop - start + 1) / 2 + self.incommensurate * stop
        steps = 2 * (self.periods + 1) * per_period
        if steps > MAX_STEPS:
            raise ValueError(
                f"about {steps:,.0f} time steps over all cases exceed the limit of {MAX_STEPS:,}; "
                "narrow steps_per_period, or use fewer incommensurate steps or periods"
            )
        return self


#: Even times of the common grid on which the studies score every method.
GRID_POINTS = 20_001


class WorkPrecisionStudy(StrictModel):
    """Error against cost: Newmark's two methods and scipy's ``solve_ivp`` (spec section 11).

    Both Newmark methods at each of ``steps_per_period``, the improved one
    also through the batch solver at ``batch_cases`` identical cases (for the
    steps up to ``batch_max_steps_per_period``; 0 cases leaves these rows
    out), each of ``solvers`` at each ``rtol`` with
    ``atol = rtol * atol_factor``, with and without events at v = 0, and
    SUNDIALS CVODE with each method of ``cvode`` (a root function on v).
    Every run is scored on one grid of ``grid_points`` even times (and the
    exact switch times). ``timing`` adds CPU times, each the median of
    ``repeats`` runs.
    """

    periods: Annotated[float, Field(ge=1, le=MAX_PERIODS, allow_inf_nan=False)] = 10.0
    steps_per_period: list[StepsPerPeriod] = [20 * 2**k for k in range(12)]
    # scipy raises an rtol below 100 machine epsilons to that value; half
    # decades, so that the cost of a target does not hinge on one setting
    rtol: list[Annotated[float, Field(ge=1e-13, lt=1, allow_inf_nan=False)]] = [
        value for e in range(2, 10) for value in (float(f"1e-{e}"), float(f"3.16e-{e + 1}"))
    ] + [1e-10]
    atol_factor: Annotated[float, Field(gt=0, le=1, allow_inf_nan=False)] = 1e-3
    grid_points: Annotated[int, Field(ge=2, le=1_000_001)] = GRID_POINTS
    solvers: list[Literal["RK23", "RK45", "DOP853", "Radau", "BDF", "LSODA"]] = [
        "RK45",
        "DOP853",
        "LSODA",
        "Radau",
    ]
    cvode: list[Literal["Adams", "BDF"]] = ["Adams", "BDF"]
    batch_cases: Annotated[int, Field(ge=0, le=MAX_BATCH_CASES)] = 10_000
    batch_max_steps_per_period: StepsPerPeriod = 1280
    timing: bool = False
    repeats: Annotated[int, Field(ge=1, le=99)] = 3

    _distinct_values = field_validator("steps_per_period", "rtol", "solvers", "cvode")(_distinct)

    @model_validator(mode="after")
    def _bounded(self) -> WorkPrecisionStudy:
        if not (self.steps_per_period and self.rtol and self.solvers):
            raise ValueError("steps_per_period, rtol and solvers need one value each at least")
        Case(steps_per_period=max(self.steps_per_period), periods=self.periods)
        return self

    def atol(self, rtol: float) -> float:
        """Absolute tolerance that goes with ``rtol``."""
        return rtol * self.atol_factor

    @property
    def parts(self) -> list[str]:
        """Name the study's jobs: ``newmark`` (both methods and the batch), each solver."""
        return ["newmark", *self.solvers, *(f"CVODE-{method}" for method in self.cvode)]


class Studies(StrictModel):
    """The studies beyond the paper (spec section 9)."""

    convergence: ConvergenceStudy = ConvergenceStudy()
    design: DesignStudy = DesignStudy()
    sensitivity: SensitivityStudy = SensitivityStudy()
    workprecision: WorkPrecisionStudy = WorkPrecisionStudy()


#: The checkout's own folders, which an output folder may not be or be inside.
SOURCE_FOLDERS = (
    "src", "paper", "workflow", "tests", "configs", "docs", "benchmarks", "scripts",
    "requirements", "profiles", ".ci", ".git", ".snakemake", ".venv",
)  # fmt: skip
_FOLDER_NAME = re.compile(r"[A-Za-z0-9_][A-Za-z0-9_.-]*")


def _output_folder(path: str) -> str:
    """Refuse an output folder that is not a plain relative path beside the sources."""
    parts = path.rstrip("/").split("/")
    if path.startswith("/") or not all(_FOLDER_NAME.fullmatch(p) for p in parts):
        raise ValueError(
            "must be a relative path of plain folder names (letters, digits, _ . -; "
            "not . or ..), e.g. results-mine"
        )
    if parts[0] in SOURCE_FOLDERS:
        raise ValueError(
            f"is in the checkout's source folder {parts[0]}/; give a folder of its own, "
            "e.g. results-mine"
        )
    return "/".join(parts)


class PipelineConfig(StrictModel):
    """The whole ``config.yaml``; its defaults are the paper's study.

    ``output_dir`` is the folder, relative to the working folder, that
    everything a build makes goes under (logs included), so that two
    studies with their own folders share no file.
    """

    output_dir: Annotated[str, AfterValidator(_output_folder)] = "results"
    model: ModelParams = ModelParams()
    simulation: SimulationSettings = SimulationSettings()
    cases: CaseList = CaseList()
    paper: PaperSettings = PaperSettings()
    studies: Studies = Studies()

    @model_validator(mode="after")
    def _cases_valid(self) -> PipelineConfig:
        self.case_list()  # each case within its bounds, with its overrides applied
        if problem := self.studies.design.damping_problem(self.model):
            raise ValueError(f"studies.design: {problem}")
        return self

    def case_list(self) -> dict[str, Case]:
        """Cases by id, in figure order: the grid, then the extra items."""
        shared = self.simulation.model_dump()
        cases = [
            (
                f"cases.grid (steps_per_period {n}, method {method})",
                dict(model=self.model, steps_per_period=n, method=method, **shared),
            )
            for n in self.cases.grid.steps_per_period
            for method in self.cases.grid.method
        ]
        for k, item in enumerate(self.cases.extra):
            model = self.model.model_dump() | item.model.model_dump(exclude_none=True)
            settings = shared | item.simulation.model_dump(exclude_none=True)
            values = dict(
                model=model, steps_per_period=item.steps_per_period, T=item.T, method=item.method
            )
            cases.append((f"cases.extra[{k}]", values | settings))
        for k, sweep in enumerate(self.cases.sweep):
            for index, point in enumerate(sweep.points()):
                model = self.model.model_dump() | {
                    name.removeprefix("model."): value
                    for name, value in point.items()
                    if name.startswith("model.")
                }
                values = shared | dict(model=model, method=point["method"])
                values |= {n: point[n] for n in ("steps_per_period", "T", "periods") if n in point}
                cases.append((f"cases.sweep[{k}] ({sweep.ids()[index]})", values))
        built = []
        for where, values in cases:
            try:
                built.append(Case.model_validate(values))
            except ValidationError as error:
                first = format_validation_error(error, Case).splitlines()[0]
                raise ValueError(f"{where}: {first}") from None
        return dict(zip(self.cases.ids(), built, strict=True))


class ConfigError(ValueError):
    """An invalid pipeline configuration; the message names every bad key path."""


def load_pipeline_config(values: dict) -> PipelineConfig:
    """Validate a parsed ``config.yaml`` (or a merge of several).

    A run loads it with :func:`piperobot.plan.load_plan`, which also refuses
    a config of more than :data:`MAX_JOBS` jobs.

    Raises
    ------
    ConfigError
        With one line per problem, each starting with the full key path.
    """
    try:
        return PipelineConfig.model_validate(values)
    except ValidationError as error:
        raise ConfigError(format_validation_error(error, PipelineConfig)) from None


def config_schema() -> dict:
    """JSON Schema of ``config.yaml``, for editors and for checking by hand."""
    schema = PipelineConfig.model_json_schema()
    schema["$schema"] = "https://json-schema.org/draft/2020-12/schema"
    schema["title"] = "piperobot config.yaml"
    return schema
