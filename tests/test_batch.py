import math

import numpy as np
import pytest
from hypothesis import event, given, settings
from hypothesis import strategies as st

from piperobot.config import Case, ModelParams
from piperobot.numerics.batch import drift_last_period_batch, simulate_batch
from piperobot.numerics.exact import solve_exact
from piperobot.numerics.interpolation import hermite_displacement
from piperobot.numerics.methods import simulate
from piperobot.numerics.steady import (
    drift_exact_last_period,
    drift_steady_exact,
    exact_drifts,
    period_map,
)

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


@settings(derandomize=True, max_examples=60, deadline=None)
@given(st.lists(cases(), min_size=1, max_size=6))
def test_batch_gives_the_single_case_samples(batch):
    singles = [simulate(case) for case in batch]
    for case, samples, single in zip(batch, simulate_batch(batch), singles, strict=True):
        assert_same_samples(samples, single)
        v = single["v"].to_numpy()
        event(f"{case.method}, {'with' if np.any(v[:-1] * v[1:] <= 0) else 'no'} sign changes")
    event(f"{len({len(single) for single in singles})} lengths in the batch")


@settings(derandomize=True, max_examples=60, deadline=None)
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


# ---------------------------------------------------------------------------
# exact drift from the period map


def direct_last_period(p, periods):
    """x(t_end) - x(t_end - P) of one long exact solve from t = 0."""
    t_end = periods * p.period
    x, _, _ = solve_exact(p, t_end)(np.array([t_end - p.period, t_end]))
    return x[1] - x[0]


EXACT_MODELS = [
    ModelParams(),
    ModelParams(omega=5.0, h2=0.05),
    ModelParams(omega=0.1, h2=0.05),
    ModelParams(f=-1.3, v0=0.7, x0=2.0),
    ModelParams(h1=0.3, h2=1.2, f=0.8, v0=-2.0),
    ModelParams(h2=0.0),  # velocity touches 0 once a period
    ModelParams(h2=0.0, v0=-0.5),
    ModelParams(h2=0.0, f=-1.0),
    ModelParams(h1=0.0, h2=0.0, v0=0.3),
]


@pytest.mark.parametrize("p", EXACT_MODELS)
@pytest.mark.parametrize("periods", [1.0, 7.5, 100.0])
def test_exact_last_period_drift_equals_the_long_solve(p, periods):
    # both are the same closed-form phases, one period at a time against
    # one run; they differ by rounding in t and x (measured <= 7e-14)
    expected = direct_last_period(p, periods)
    assert drift_exact_last_period(p, periods) == pytest.approx(expected, rel=1e-10)
    assert exact_drifts(p, periods)[0] == pytest.approx(expected, rel=1e-10)


def test_exact_last_period_drift_is_nan_below_one_period():
    assert math.isnan(drift_exact_last_period(ModelParams(), 0.8))


@pytest.mark.parametrize(
    "p",
    [
        ModelParams(),
        ModelParams(omega=5.0, h2=0.05),
        ModelParams(omega=0.1, h2=0.05),
        ModelParams(omega=2.0, h2=0.5, f=-0.7, v0=1.0),
        ModelParams(h1=0.3, h2=1.2, f=0.8, v0=-2.0),
    ],
)
def test_steady_drift_against_200_periods_of_the_exact_solution(p):
    steady = drift_steady_exact(p)
    # after 200 periods the transient is slope**199 of its start: far below
    # rounding at these points, so the last period is on the orbit
    assert period_map(p, p.v0).slope ** 199 < 1e-15
    # x reaches 200 drifts, so its rounding is ~1e-13 of one drift
    assert steady == pytest.approx(direct_last_period(p, 200.0), rel=1e-10)
    # the shared evaluation reads the same drift off the settled iterates
    assert exact_drifts(p, 100.0)[1] == pytest.approx(steady, rel=1e-12)


@pytest.mark.parametrize("f", [1.0, 2.5])
@pytest.mark.parametrize("omega", [0.5, 1.0, 3.0])
def test_steady_drift_without_forward_friction_is_the_touching_orbit(f, omega):
    # h2 = 0 from rest: v = (f/w)(1 - cos wt) >= 0 touches 0 each period
    # without switching, so the drift per period is (f/w) * (2 pi/w)
    p = ModelParams(omega=omega, f=f, h2=0.0)
    assert drift_steady_exact(p) == pytest.approx(2 * math.pi * f / omega**2, rel=1e-12)
    # started forward it never stops: every period adds v0 * P on top
    moving = ModelParams(omega=omega, f=f, h2=0.0, v0=0.4)
    assert drift_steady_exact(moving) == pytest.approx(
        0.4 * moving.period + 2 * math.pi * f / omega**2, rel=1e-12
    )


@pytest.mark.parametrize(
    "p",
    [
        ModelParams(omega=1.12, h2=0.0, v0=-0.8),
        ModelParams(omega=0.1, h2=0.0, f=-1.0),
        ModelParams(omega=4.0, h2=0.0, f=-1.0, v0=0.3),
    ],
)
def test_steady_drift_without_forward_friction_from_other_starts(p):
    # from behind or with f < 0 the motion creeps onto the touching orbit
    # (like 1/k^2 over k periods); the search stops where F moves v by no
    # more than its rounding, about 1e-10 short of it (measured <= 3e-10)
    touching = 2 * math.pi * abs(p.f) / p.omega**2
    assert drift_steady_exact(p) == pytest.approx(touching, rel=2e-9)
    assert exact_drifts(p, 100.0)[1] == pytest.approx(touching, rel=2e-9)


@pytest.mark.parametrize("h2", [0.2, 0.5])
@pytest.mark.parametrize("f", [1.0, -1.0])
def test_mean_velocity_approaches_the_quasi_static_limit(h2, f):
    # as w -> 0, v ~ f sin(wt)/2h and the mean velocity tends to
    # (|f|/pi)(1/(2 h2) - 1/(2 h1)); the sign of f only shifts the phase,
    # h2 < h1 sets the direction. The first correction is of second order
    # in w/(2 h2): measured -0.3 (w/(2 h2))^2, so a bound of 1 times that
    # holds with room, and halving w divides the deviation by about 4.
    h1 = 1.0
    limit = (abs(f) / math.pi) * (1 / (2 * h2) - 1 / (2 * h1))

    def deviation(omega):
        p = ModelParams(omega=omega, f=f, h1=h1, h2=h2)
        return drift_steady_exact(p) * omega / (2 * math.pi) / limit - 1.0

    small = deviation(0.1)
    assert abs(small) <= (0.1 / (2 * h2)) ** 2
    assert 3.0 < small / deviation(0.05) < 4.5
