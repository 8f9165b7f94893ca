import math

import numpy as np
import pytest
from hypothesis import event, given, settings
from hypothesis import strategies as st
from quickloop import examples

from piperobot.config import Case, ModelParams
from piperobot.numerics.batch import drift_last_period_batch, simulate_batch
from piperobot.numerics.interpolation import hermite_displacement
from piperobot.numerics.methods import simulate

FLOAT_COLUMNS = ["t", "x", "v", "a", "va", "P", "coef"]
# spec section 9: the batch gives the single-case loop's samples to 1e-12
# relative. Both run the same operations in the same order, so they agree
# to the last bit wherever np.sin and math.sin do; 1e-12 of each column's
# scale leaves room for a last-bit difference of the two sines elsewhere.
BATCH_RTOL = 1e-12


def assert_same_samples(batch, single):
    assert len(batch) == len(single)
    assert np.array_equal(batch["crossing"], single["crossing"])
    for column in FLOAT_COLUMNS:
        expected = single[column].to_numpy()
        scale = max(np.max(np.abs(expected)), np.finfo(float).tiny)
        np.testing.assert_allclose(batch[column], expected, rtol=0, atol=BATCH_RTOL * scale)


def single_drift(case):
    """Drift over the last period from the single-case samples, and the size of x."""
    samples = simulate(case)
    t, x, v = (samples[name].to_numpy() for name in "txv")
    return x[-1] - hermite_displacement(t, x, v, t[-1] - case.model.period), np.max(np.abs(x))


# admissible models (spec section 1), kept to a few thousand steps per case
models = st.builds(
    ModelParams,
    omega=st.floats(0.3, 5.0),
    f=st.one_of(st.floats(-2.0, 2.0), st.sampled_from([1.0, -1.0])),
    h1=st.one_of(st.floats(0.0, 2.0), st.just(0.0)),
    h2=st.one_of(st.floats(0.0, 2.0), st.just(0.0)),
    x0=st.floats(-1.0, 1.0),
    v0=st.one_of(st.just(0.0), st.floats(-1.5, 1.5)),
)


@st.composite
def cases(draw):
    model = draw(models)
    method = draw(st.sampled_from(["conventional", "improved"]))
    periods = draw(st.one_of(st.floats(0.2, 3.0), st.sampled_from([1.0, 2.0])))
    if draw(st.booleans()):
        return Case(
            model=model,
            method=method,
            periods=periods,
            T=model.period / draw(st.floats(3.0, 60.0)),
        )
    return Case(
        model=model, method=method, periods=periods, steps_per_period=draw(st.integers(3, 60))
    )


@settings(derandomize=True, max_examples=examples(60), deadline=None)
@given(st.lists(cases(), min_size=1, max_size=6))
def test_batch_gives_the_single_case_samples(batch):
    singles = [simulate(case) for case in batch]
    for case, samples, single in zip(batch, simulate_batch(batch), singles, strict=True):
        assert_same_samples(samples, single)
        v = single["v"].to_numpy()
        event(f"{case.method}, {'with' if np.any(v[:-1] * v[1:] <= 0) else 'no'} sign changes")
    event(f"{len({len(single) for single in singles})} lengths in the batch")


@settings(derandomize=True, max_examples=examples(60), deadline=None)
@given(st.lists(cases(), min_size=1, max_size=6))
def test_drift_only_mode_equals_hermite_on_the_single_case_samples(batch):
    drifts = drift_last_period_batch(batch)
    expected, x_scale = np.array([single_drift(case) for case in batch]).T
    # NaN exactly where the run is shorter than one period
    assert np.array_equal(np.isnan(drifts), np.isnan(expected))
    assert np.array_equal(np.isnan(drifts), [case.periods < 1.0 for case in batch])
    finite = ~np.isnan(expected)
    # a difference of x values: the samples' tolerance, on the scale of x
    error = np.abs(drifts[finite] - expected[finite])
    assert np.all(error <= BATCH_RTOL * x_scale[finite])


PAPER_CASES = [
    Case(steps_per_period=n, method=m) for n in (40, 80) for m in ("conventional", "improved")
]


def test_paper_cases_bit_for_bit_where_the_sines_agree():
    frames = simulate_batch(PAPER_CASES)
    for case, samples in zip(PAPER_CASES, frames, strict=True):
        single = simulate(case)
        t = single["t"].to_numpy()
        if not np.array_equal(np.sin(t), [math.sin(value) for value in t]):
            pytest.skip("np.sin and math.sin differ on this platform")
        assert samples.equals(single)


@pytest.mark.parametrize("method", ["conventional", "improved"])
@pytest.mark.parametrize("nudge", [-1e-12, -1e-6, 0.0, 1e-12, 1e-6])
def test_merge_rule_for_a_last_step_within_a_hair_of_t_end(method, nudge):
    # 37 steps of T end within 1e-9 T of t_end when |nudge| is 1e-12
    # (merged into a single last step), and clearly short of or past it
    # when |nudge| is 1e-6
    model = ModelParams(omega=1.3, h2=0.2)
    T = 2.5 * model.period / 37 * (1.0 + nudge)
    case = Case(model=model, T=T, method=method, periods=2.5)
    single = simulate(case)
    assert_same_samples(simulate_batch([case])[0], single)
    if method == "conventional":
        assert len(single) - 1 == (38 if nudge == -1e-6 else 37)


def test_cases_of_different_lengths_and_methods_in_one_batch():
    batch = [
        Case(steps_per_period=40, method="improved", periods=10),
        Case(T=0.3, method="conventional", periods=0.5),
        Case(steps_per_period=7, method="improved", periods=3.3, model={"f": -1.0, "v0": 0.5}),
        Case(T=0.05, method="conventional", periods=1.0, model={"omega": 2.5, "h2": 0.0}),
    ]
    for case, samples in zip(batch, simulate_batch(batch), strict=True):
        assert_same_samples(samples, simulate(case))
    drifts = drift_last_period_batch(batch)
    assert math.isnan(drifts[1])
    expected = [single_drift(case)[0] for case in batch]
    np.testing.assert_allclose(drifts, expected, rtol=1e-12)


def test_an_empty_batch():
    assert simulate_batch([]) == []
    assert drift_last_period_batch([]).shape == (0,)
