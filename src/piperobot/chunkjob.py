"""The cases without figures, simulated and scored a chunk at a time on the batch solver.

A case with figures takes a job each to simulate, to score and to draw; the
others would take two jobs each for a few hundredths of a second of work,
so the pipeline runs them ``cases.chunk_size`` to a job instead, through
:func:`simulate_and_score`, and writes the same files for them.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence

import pandas as pd

from piperobot.config import MAX_STEPS, Case, full_steps
from piperobot.metrics import compute_metrics
from piperobot.numerics.batch import simulate_batch


def simulate_and_score(
    cases: Sequence[Case], steps_at_once: int = MAX_STEPS, ids: Sequence[str] | None = None
) -> Iterator[tuple[pd.DataFrame, dict[str, float | int]]]:
    """Simulate ``cases`` on the batch solver and score each; yield its samples and metrics.

    The samples are those :func:`piperobot.numerics.methods.simulate` gives
    (:func:`piperobot.numerics.batch.simulate_batch`), and the metrics those
    :func:`piperobot.metrics.compute_metrics` gives on them, so a case's files
    are the same whether it ran in a chunk or in jobs of its own.

    Parameters
    ----------
    cases : sequence of Case
        The cases, in the order their results are wanted.
    steps_at_once : int, optional
        Full steps the batch solver takes on at most in one go (a case
        counts whole, so a longer case runs alone): the samples held at once
        take the memory of one case at the step limit, as in a job of its
        own.
    ids : sequence of str, optional
        The case ids, which name the case in the error of a run that
        overflows (``case <id>: the state overflowed ...``).

    Yields
    ------
    (pandas.DataFrame, dict)
        For each case, in order: its samples and its metrics.
    """
    batch: list[int] = []  # positions in cases
    steps = 0.0
    for k, case in enumerate([*cases, None]):
        size = 0 if case is None else full_steps(case.t_end, case.time_step)
        if batch and (case is None or steps + size > steps_at_once):
            runs = [cases[i] for i in batch]
            names = None if ids is None else [ids[i] for i in batch]
            for run, samples in zip(runs, simulate_batch(runs, names), strict=True):
                yield samples, compute_metrics(samples, run)
            batch, steps = [], 0.0
        if case is not None:
            batch.append(k)
            steps += size
