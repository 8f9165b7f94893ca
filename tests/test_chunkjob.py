"""The cases without figures, simulated and scored a chunk at a time (chunkjob)."""

import runpy
from pathlib import Path
from types import SimpleNamespace

import pytest
from samplefiles import samples_bytes

from piperobot import chunkjob
from piperobot.chunkjob import (
    BATCH_CASE_STEP_COST,
    BATCH_STEP_COST,
    batch_members,
    simulate_and_score,
)
from piperobot.config import Case
from piperobot.metrics import compute_metrics, metrics_json
from piperobot.numerics.methods import SimulationError, simulate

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


@pytest.fixture(params=["alone", "batch"])
def where(request, monkeypatch):
    """Where the chunk's cases run: one by one (as these few short ones do), or, with the
    batch solver's cost per step set to nothing, all on it."""
    if request.param == "batch":
        monkeypatch.setattr(chunkjob, "BATCH_STEP_COST", 0.0)
    return request.param


@pytest.mark.parametrize("steps_at_once", [2_000_000, 500, 1])
def test_a_chunk_writes_the_bytes_of_a_job_per_case(steps_at_once, where):
    # on the batch solver in runs of at most steps_at_once full steps (1: a
    # case at a time) or one by one, every case comes out as its own jobs make it
    results = list(simulate_and_score(CHUNK, steps_at_once))
    assert sorted(k for k, _, _ in results) == list(range(len(CHUNK)))
    for k, samples, metrics in results:
        case = CHUNK[k]
        assert (samples_bytes(samples, case), metrics_json(metrics)) == files_of_its_own_jobs(case)


def test_an_empty_chunk_yields_nothing():
    assert list(simulate_and_score([])) == []


@pytest.mark.parametrize(
    ("steps", "together"),
    [
        ([1e6], []),  # one case: nothing to share a step with
        ([1e6, 1e6], []),  # two: the batch's step costs far more than two of the loop's
        ([1e4] * 50, []),  # the default chunk of short cases: still one by one
        ([1e4] * 200, list(range(200))),
        ([1e4] * 100 + [1.5e6], list(range(100))),  # the long one alone, the rest together
        # a case twice as long as 200 others costs less alone than doubling their batch
        ([2e4, *[1e4] * 200, 1.5e6, 1e3], list(range(1, 201)) + [202]),
    ],
    ids=["one", "two", "fifty", "many", "one-long", "mixed"],
)
def test_the_cases_that_share_a_batch_are_those_it_pays_for(steps, together):
    # mistakes caught: a long case dragged through a batch of short ones (the
    # batch pays for the longest's every step), many alike cases run one by one
    assert batch_members(steps) == together
    cost_alone = sum(steps)
    if together:
        longest = max(steps[k] for k in together)
        in_batch = sum(steps[k] for k in together)
        batch_cost = BATCH_STEP_COST * longest + BATCH_CASE_STEP_COST * in_batch
        assert cost_alone - in_batch + batch_cost < cost_alone


#: A valid case whose state still overflows: f = 1e100 over steps of 1.6e100.
BIG_F = Case(
    steps_per_period=4,
    method="improved",
    model={"omega": 1e-100, "f": 1e100, "h1": 1e-100, "h2": 0.0},
)
SCRIPT = Path(__file__).parents[1] / "workflow" / "scripts" / "simulate_chunk.py"


@pytest.mark.filterwarnings("ignore::RuntimeWarning")  # numpy's, as the state overflows
@pytest.mark.parametrize("steps_at_once", [2_000_000, 1])
def test_an_overflow_in_a_chunk_names_its_case(steps_at_once, where):
    # alone, in one batch with the others, and in a batch of its own
    ids = ["n40-improved", "big-f", "n30-conventional"]
    with pytest.raises(SimulationError) as info:
        list(simulate_and_score([CHUNK[0], BIG_F, CHUNK[1]], steps_at_once, ids=ids))
    assert str(info.value).startswith("case big-f: the state overflowed at t = ")


def test_a_failing_chunk_job_names_its_case_in_one_line(tmp_path, capsys):
    # the job's script, in-process, given what Snakemake gives it
    ids = ["n40-improved", "big-f"]
    log = tmp_path / "logs" / "1.log"
    job = SimpleNamespace(
        log=[str(log)],
        params=SimpleNamespace(
            chunk=1, ids=ids, cases=[CHUNK[0].model_dump_json(), BIG_F.model_dump_json()]
        ),
        output=SimpleNamespace(
            samples=[str(tmp_path / f"{i}.parquet") for i in ids],
            metrics=[str(tmp_path / f"{i}.json") for i in ids],
        ),
    )
    with pytest.raises(SystemExit) as stop:
        runpy.run_path(str(SCRIPT), init_globals={"snakemake": job})
    assert stop.value.code == 1
    (line,) = capsys.readouterr().err.splitlines()
    assert line.startswith("simulate_chunk 1 failed: case big-f: the state overflowed at t = ")
    assert line.endswith(f"(traceback in {log})")
