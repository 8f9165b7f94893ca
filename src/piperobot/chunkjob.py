"""The cases without figures, simulated and scored a chunk at a time.

A case with figures takes a job each to simulate, to score and to draw; the
others would take two jobs each for a few hundredths of a second of work,
so the pipeline runs them ``cases.chunk_size`` to a job instead, through
:func:`simulate_and_score`, and writes the same files for them.

Inside a chunk, each case runs where it runs fastest. The batch solver pays
for every step of the batch whatever the number of cases in it, about
:data:`BATCH_STEP_COST` steps of the single-case loop, and then
:data:`BATCH_CASE_STEP_COST` of one for each case's step: so many cases
whose steps add up to far more than the longest one's run together, and a
long case with few partners runs alone (:func:`batch_members`). Either way
a case's samples are the same to the bit.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence

import pandas as pd

from piperobot.config import MAX_STEPS, Case, full_steps
from piperobot.metrics import compute_metrics
from piperobot.numerics.batch import simulate_batch
from piperobot.numerics.methods import SimulationError, simulate

#: The batch solver's cost of one step of the whole batch, and of one step of
#: one case in it, in steps of the single-case loop (benchmarks/bench_chunks.py).
BATCH_STEP_COST = 50.0
BATCH_CASE_STEP_COST = 0.35


def batch_members(steps: Sequence[float]) -> list[int]:
    """Choose the cases that run together on the batch solver; the others run one by one.

    Parameters
    ----------
    steps : sequence of float
        Each case's full steps.

    Returns
    -------
    list of int
        Positions in ``steps``, ascending: the cases shorter than some
        length, where the batch of them all costs less than running them
        one by one (each shorter case added to a batch costs
        :data:`BATCH_CASE_STEP_COST` of its steps in the loop's, so the
        batch, if any, is every case from some length down). Empty when no
        batch pays.
    """
    longest_first = sorted(range(len(steps)), key=lambda k: (-steps[k], k))
    rest = float(sum(steps))  # steps of the cases from i on
    alone = 0.0  # loop cost of the i longest, run one by one
    best_cost, best_start = rest, len(steps)  # everything one by one
    for i, k in enumerate(longest_first):
        batch = BATCH_STEP_COST * steps[k] + BATCH_CASE_STEP_COST * rest
        if alone + batch < best_cost:
            best_cost, best_start = alone + batch, i
        alone += steps[k]
        rest -= steps[k]
    return sorted(longest_first[best_start:])


def simulate_and_score(
    cases: Sequence[Case], steps_at_once: int = MAX_STEPS, ids: Sequence[str] | None = None
) -> Iterator[tuple[int, pd.DataFrame, dict[str, float | int]]]:
    """Simulate ``cases`` where each runs fastest and score each; yield its samples and metrics.

    The samples are those :func:`piperobot.numerics.methods.simulate` gives
    (through it or :func:`piperobot.numerics.batch.simulate_batch`, as
    :func:`batch_members` chooses), and the metrics those
    :func:`piperobot.metrics.compute_metrics` gives on them, so a case's
    files are the same whether it ran in a chunk or in jobs of its own.

    Parameters
    ----------
    cases : sequence of Case
        The cases of the chunk.
    steps_at_once : int, optional
        Full steps the batch solver takes on at most in one go (a case
        counts whole): the samples held at once take the memory of one
        case at the step limit, as in a job of its own.
    ids : sequence of str, optional
        The case ids, which name the case in the error of a run that
        overflows (``case <id>: the state overflowed ...``).

    Yields
    ------
    (int, pandas.DataFrame, dict)
        For each case, as it is done: its position in ``cases``, its
        samples and its metrics. The cases that run alone come first, in
        order, then those of the batch runs, in order.
    """
    steps = [full_steps(case.t_end, case.time_step) for case in cases]
    together = batch_members(steps)
    chosen = set(together)
    for k, case in enumerate(cases):
        if k not in chosen:
            try:
                samples = simulate(case)
            except SimulationError as error:
                if ids is None:
                    raise
                raise SimulationError(f"case {ids[k]}: {error}") from None
            yield k, samples, compute_metrics(samples, case)
    batch: list[int] = []  # positions in cases
    held = 0.0
    for member in [*together, None]:
        size = 0.0 if member is None else steps[member]
        if batch and (member is None or held + size > steps_at_once):
            runs = [cases[i] for i in batch]
            names = None if ids is None else [ids[i] for i in batch]
            for i, run, samples in zip(batch, runs, simulate_batch(runs, names), strict=True):
                yield i, samples, compute_metrics(samples, run)
            batch, held = [], 0.0
        if member is not None:
            batch.append(member)
            held += size
