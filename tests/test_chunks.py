"""The cases without figures, simulated and scored a chunk at a time (studies.chunks)."""

import pytest

from piperobot.config import Case
from piperobot.io import samples_bytes
from piperobot.metrics import compute_metrics, metrics_json
from piperobot.numerics.methods import simulate
from piperobot.studies.chunks import simulate_and_score

CHUNK = [
    Case(steps_per_period=40, method="improved"),
    Case(steps_per_period=30, method="conventional", periods=3.5),
    Case(T=0.05, method="improved", model={"v0": 0.5, "h2": 0.0}),
    Case(steps_per_period=7, method="improved", periods=2.2, model={"f": -1.0}),
]


def files_of_its_own_jobs(case):
    """What simulate_case and compute_metrics write for ``case``."""
    samples = simulate(case)
    return samples_bytes(samples, case), metrics_json(compute_metrics(samples, case))


@pytest.mark.parametrize("steps_at_once", [2_000_000, 500, 1])
def test_a_chunk_writes_the_bytes_of_a_job_per_case(steps_at_once):
    # the batch splits into runs of at most steps_at_once full steps (1: a
    # case at a time), and every case comes out as its own jobs make it
    results = list(simulate_and_score(CHUNK, steps_at_once))
    assert len(results) == len(CHUNK)
    for case, (samples, metrics) in zip(CHUNK, results, strict=True):
        assert (samples_bytes(samples, case), metrics_json(metrics)) == files_of_its_own_jobs(case)


def test_an_empty_chunk_yields_nothing():
    assert list(simulate_and_score([])) == []
