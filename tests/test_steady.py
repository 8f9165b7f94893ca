import math

import numpy as np
import pytest
from hypothesis import event, given, settings
from hypothesis import strategies as st
from quickloop import examples

from piperobot.config import DesignStudy, ModelParams
from piperobot.numerics import steady
from piperobot.numerics.exact import solve_exact
from piperobot.numerics.phases import Moving, Phase, iter_phases, next_switch, phase_ends
from piperobot.numerics.steady import (
    WEAK_DAMPING,
    drift_exact_last_period,
    drift_steady_exact,
    exact_drifts,
    exact_drifts_batch,
    last_switches_batch,
    period_map,
)
from piperobot.studies.design import design_points, point_model

# ---------------------------------------------------------------------------
# exact drift from the period map, one point at a time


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


# ---------------------------------------------------------------------------
# many points at once

# The batch runs the engine of the single-point code (numerics.phases) on
# arrays: the same formulas, brackets and Newton rules, with numpy's exp,
# sin and cos for math's, so it differs from it by rounding only: measured
# <= 1.3e-13 relative. A drift
# or velocity near zero (h1 = h2 makes the drift vanish by symmetry) is
# rounding itself, whose size is set by the terms of the one-period
# solution, up to the velocity scale |v0| + |f|/w (times P for x), each
# rounded to 1e-16 of it: hence the floor of 1e-14 of that scale.
BATCH_RTOL = 1e-12
FLOOR = 1e-14

# the first choice keeps most points on the batch path (WEAK_DAMPING). No
# subnormal numbers: with f = 2e-313 every state is subnormal, and the batch
# and single-point paths then differed by 1e-314 where the bound is 5e-324,
# but only when some other test files ran first (numpy's vectorised loops
# treating such values by the alignment of an array is the likely cause)
finite = dict(allow_subnormal=False)
EPS = np.finfo(np.float64).eps
friction = st.one_of(st.floats(0.05, 5.0), st.floats(0.0, 5.0, **finite), st.just(0.0))
batch_models = st.builds(
    ModelParams,
    omega=st.floats(0.05, 20.0),
    f=st.one_of(st.floats(-5.0, 5.0, **finite), st.just(0.0)),
    h1=friction,
    h2=friction,
    v0=st.one_of(st.floats(-3.0, 3.0, **finite), st.just(0.0)),
)
durations = st.one_of(
    st.integers(1, 150).map(float),
    st.floats(0.5, 150.0),
    st.floats(0.5, 2.0),  # near one period
)


def velocity_scale(p, v=None):
    return abs(p.v0 if v is None else v) + abs(p.f) / p.omega


def assert_close(got, expected, scale):
    got, expected = np.asarray(got), np.asarray(expected)
    assert np.array_equal(np.isnan(got), np.isnan(expected))
    error = np.abs(got - expected)
    bound = BATCH_RTOL * np.abs(expected) + FLOOR * np.asarray(scale)
    assert np.all(np.isnan(expected) | (error <= bound)), (got, expected)


def is_weak(p):
    return min(p.h1, p.h2) * p.period < WEAK_DAMPING


@settings(derandomize=True, max_examples=examples(60), deadline=None)
@given(st.lists(batch_models, min_size=1, max_size=8), durations)
def test_batch_gives_the_single_point_drifts(models, periods):
    last, steady_drift = exact_drifts_batch(models, periods)
    expected = np.array([exact_drifts(p, periods) for p in models])
    size = [velocity_scale(p) * p.period for p in models]
    assert_close(last, expected[:, 0], size)
    assert_close(steady_drift, expected[:, 1], size)
    batch = sum(not is_weak(p) for p in models)
    event(f"{'no' if not batch else 'some' if batch < len(models) else 'all'} points in the batch")
    event("under one period" if periods < 1 else f"whole periods: {periods == int(periods)}")


@settings(derandomize=True, max_examples=examples(100), deadline=None)
@given(st.lists(st.tuples(batch_models, st.one_of(st.floats(-3.0, 3.0, **finite), st.just(0.0)))))
def test_batch_period_map_and_its_switches_equal_the_single_point_ones(starts):
    # the batch period map serves every model, weakly damped ones included
    models = [p for p, _ in starts]
    v = np.array([v for _, v in starts], dtype=np.float64)
    (v_end, dx, slope), switches = steady._period_maps(steady._Points.of(models), v)
    for i, p in enumerate(models):
        expected = period_map(p, v[i])
        scale = velocity_scale(p, v[i])
        assert_close(v_end[i], expected.v_end, scale)
        assert_close(dx[i], expected.dx, scale * p.period)
        times = [phase.t0 for phase in iter_phases(p, p.period, 0.0, v[i])][1:]
        # the slope exp(-integral of 2h) moves with the switch times: by up to
        # 2 max(h1, h2) times their tolerance below, relative
        switch_tolerance = 1e-8 * p.period
        slope_scale = 2 * max(p.h1, p.h2) * switch_tolerance * expected.slope / FLOOR
        assert_close(slope[i], expected.slope, slope_scale)
        times = (times + [math.nan] * steady.GUESSED_SWITCHES)[: steady.GUESSED_SWITCHES]
        # where the velocity barely leaves zero (a start at rest, a touch)
        # the switch is a double root to rounding, which either code locates
        # to sqrt(eps) ~ 1.5e-8 of P only; a wrong switch shows at 1e-3
        np.testing.assert_allclose(switches[i], times, rtol=0, atol=switch_tolerance)
        event(f"{sum(not math.isnan(t) for t in times)} switches")


@settings(derandomize=True, max_examples=examples(60), deadline=None)
@given(st.lists(batch_models, min_size=1, max_size=6), st.integers(1, 40))
def test_batch_last_switches_are_those_of_the_whole_solution(models, periods):
    for expected in assert_last_switches_of_whole_solutions(models, periods):
        event(f"{sum(math.isnan(t) for t in expected)} kinds without a switch")


def assert_last_switches_of_whole_solutions(models, periods):
    """Check last_switches_batch against solve_exact run by run; return the expected pairs."""
    backward, forward = last_switches_batch(models, periods)
    pairs = []
    for i, p in enumerate(models):
        expected = solve_exact(p, periods * p.period).last_switches()
        pairs.append(expected)
        for got, want in zip((backward[i], forward[i]), expected, strict=True):
            assert math.isnan(got) == math.isnan(want), (p, periods)
            if math.isnan(want):
                continue
            # a switch is where v = 0: a rounding error dv of the velocity
            # moves it by dv / |a|, with a = f sin(wt) there, and both codes
            # know v to a few hundred ulps of its scale |v0| + |f|/w (a thousand
            # below); the batch adds (periods - 1) P to a time in the last
            # period, the whole solution carries absolute time: a few ulps of
            # t_end (1e-14 of it below). Measured at most 3% of this bound in
            # 6,000 random cases; a touch-like double root (a near 0) is
            # located to sqrt(eps) only, and the bound grows accordingly.
            scale = abs(p.v0) + abs(p.f) / p.omega
            a = abs(p.f * math.sin(p.omega * want))
            tolerance = 1e-14 * periods * p.period + 1e3 * EPS * scale / max(a, 1e-300)
            assert abs(got - want) <= tolerance, (p, periods, got, want)
    return pairs


weak_models = st.builds(
    lambda omega, small, other, swap, f, v0: ModelParams(
        omega=omega,
        f=f,
        h1=other if swap else small * omega,
        h2=small * omega if swap else other,
        v0=v0,
    ),
    omega=st.floats(0.05, 20.0),
    # h * P / w, below the bound (is_weak's <) by more than the rounding of h * P
    small=st.one_of(st.just(0.0), st.floats(0.0, 0.999 * WEAK_DAMPING / (2 * math.pi))),
    other=st.one_of(st.just(0.0), st.floats(0.0, 5.0)),
    swap=st.booleans(),
    f=st.floats(-5.0, 5.0, **finite),
    v0=st.one_of(st.floats(-3.0, 3.0, **finite), st.just(0.0)),
)


@settings(derandomize=True, max_examples=examples(40), deadline=None)
@given(st.lists(weak_models, min_size=1, max_size=6), st.integers(1, 40))
def test_batch_last_switches_of_weakly_damped_runs(models, periods):
    # read off the last period like the others (no run solved whole for its
    # weak damping): the iterates of F only accumulate rounding, so the
    # switches are the whole solution's to the bound of the test above
    # (measured: at most 12% of it in 800 such runs)
    assert all(is_weak(p) for p in models)
    assert_last_switches_of_whole_solutions(models, periods)


swamped_models = st.builds(
    ModelParams,
    omega=st.floats(0.03, 10.0),
    f=st.builds(lambda sign, e: sign * 10.0**e, st.sampled_from([-1.0, 1.0]), st.floats(-250, -3)),
    h1=st.floats(0.0, 5.0),
    h2=st.floats(0.0, 5.0),
    v0=st.floats(0.1, 3.0) | st.floats(-3.0, -0.1),
)


@settings(derandomize=True, max_examples=examples(40), deadline=None)
@given(st.lists(swamped_models, min_size=1, max_size=6), st.integers(1, 40))
def test_batch_last_switches_of_runs_whose_force_is_far_below_v0(models, periods):
    # the forced velocity down to 1e-250 of v0: the whole solution switches
    # once v0's velocity has decayed below it, as the period map does (the
    # touch band decays with it), so no such run is solved whole
    assert_last_switches_of_whole_solutions(models, periods)


@pytest.mark.parametrize(
    "p",
    [
        ModelParams(h2=0.0),  # forward for good: touches zero, never switches
        ModelParams(h2=0.0, v0=-0.5),  # one switch into the forward phase, in the first period
        ModelParams(f=0.0, v0=0.3),  # decays without a switch
        ModelParams(omega=20.0, h1=0.01, h2=0.01),  # weakly damped
        # forced velocity 1e-210 of v0: it switches once v0's velocity has
        # decayed below it, in the whole solution as in a later period
        ModelParams(omega=0.0625, f=1.3e-211, v0=1.0, h2=2.0),
    ],
)
def test_batch_last_switches_where_the_last_period_has_none_of_a_kind(p):
    got = last_switches_batch([p, ModelParams()], 30)
    expected = solve_exact(p, 30 * p.period).last_switches()
    # the same switches: solved whole, or read off the last period (to the
    # rounding of absolute time, 1e-14 of 30 periods below)
    np.testing.assert_allclose(np.array(got)[:, 0], expected, rtol=1e-14, equal_nan=True)
    assert not np.isnan(np.array(got)[:, 1]).any()  # the default model switches both ways


@pytest.mark.parametrize(
    "p",
    [
        ModelParams(h2=0.0),  # from rest the velocity touches zero at t = P
        ModelParams(h2=0.0, f=-1.0),
        ModelParams(h1=0.0, h2=0.0),
        ModelParams(omega=0.05, h1=5.0, h2=5.0),  # c P = 1260: strongly damped
        ModelParams(omega=20.0, h1=5.0, h2=0.05),
        ModelParams(f=0.0),  # no force: the velocity decays, never switches
    ],
)
@pytest.mark.parametrize("v", [0.0, 1e-9, -0.5, 3.0])
def test_batch_period_map_at_the_corner_cases(p, v):
    (v_end, dx, slope), switches = steady._period_maps(steady._Points.of([p]), np.array([v]))
    expected = period_map(p, v)
    scale = velocity_scale(p, v)
    assert_close(v_end, [expected.v_end], scale)
    assert_close(dx, [expected.dx], scale * p.period)
    assert_close(slope, [expected.slope], 0.0)
    count = len(list(iter_phases(p, p.period, 0.0, v))) - 1
    assert np.sum(~np.isnan(switches)) == min(count, steady.GUESSED_SWITCHES)
    if p.h2 == 0.0 and p.f > 0.0 and v == 0.0:
        # touching, not crossing: the whole period forward, v = (f/w)(1 - cos wt)
        assert count == 0
        assert dx[0] == pytest.approx(2 * math.pi * p.f / p.omega**2, rel=1e-12)


@pytest.mark.parametrize("spacing", [pytest.param("linear", marks=pytest.mark.sweep), "log"])
def test_batch_on_the_design_maps_points(spacing, monkeypatch):
    # the paper's map (log spacing), and the same frequencies spaced evenly
    study, model = DesignStudy(omega={"spacing": spacing}), ModelParams()
    points = design_points(study)
    models = [point_model(model, w, r) for w, r in points]
    single = []
    monkeypatch.setattr(steady, "exact_drifts", lambda p, n: single.append(p) or (0.0, 0.0))
    last, steady_drift = exact_drifts_batch(models, study.periods)
    monkeypatch.undo()
    assert not single  # no point of the map is left to the single-point code
    expected = np.array([exact_drifts(p, study.periods) for p in models])
    # drifts here are far from zero: relative agreement alone
    np.testing.assert_allclose(last, expected[:, 0], rtol=BATCH_RTOL, atol=0)
    np.testing.assert_allclose(steady_drift, expected[:, 1], rtol=BATCH_RTOL, atol=0)


def test_weakly_damped_points_get_the_single_point_result_itself():
    # their steady drift is settled by the rounding of F (see WEAK_DAMPING)
    models = [ModelParams(h2=0.0, v0=-0.5), ModelParams(omega=4.0, h2=1e-4), ModelParams()]
    assert [is_weak(p) for p in models] == [True, True, False]
    last, steady_drift = exact_drifts_batch(models, 30.5)
    for i in range(2):
        assert (last[i], steady_drift[i]) == exact_drifts(models[i], 30.5)


def test_batch_below_one_period_and_empty():
    models = [ModelParams(), ModelParams(omega=3.0, v0=0.4)]
    last, steady_drift = exact_drifts_batch(models, 0.7)
    assert np.all(np.isnan(last))
    assert_close(steady_drift, [drift_steady_exact(p) for p in models], 1.0)
    last, steady_drift = exact_drifts_batch([], 100)
    assert last.shape == steady_drift.shape == (0,)


def test_a_velocity_within_rounding_of_zero_is_a_touch_not_a_switch():
    # undamped forward phase: v = v0 + (f/w)(1 - cos wt) is back at v0 at
    # t = P; with v0 = -1e-17, far below the noise rule's 64 ulps of the
    # scale, the engine sees no sign change at t = P/2 or P, on floats as on
    # arrays
    p = ModelParams(h2=0.0)
    phase = Phase(0.0, 0.0, -1e-17, 1, 0.0)
    assert next_switch(p, phase, p.period) is None
    moving = Moving.of(*(np.array([v]) for v in (p.omega, p.f, 0.0, phase.v0, 0.0, 1.0)))
    assert np.isnan(phase_ends(moving, np.array([p.period]))[0])
