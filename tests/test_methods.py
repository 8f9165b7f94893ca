"""The single-case stepping loops (numerics.methods) against the spec and the exact solution."""

import math

import numpy as np
import pandas as pd
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from quickloop import examples

from piperobot.config import Case, ModelParams
from piperobot.metrics import compute_metrics
from piperobot.numerics.exact import solve_exact
from piperobot.numerics.integrators import newmark_step
from piperobot.numerics.methods import simulate
from piperobot.numerics.model import forward_phase, friction_coefficient
from piperobot.numerics.samples import samples_frame
from piperobot.numerics.stepping import MERGE_FRACTION, full_steps

PERIOD = 2 * math.pi


@pytest.mark.parametrize("method", ["conventional", "improved"])
def test_first_step_uses_h1_and_starts_from_rest(method):
    samples = simulate(Case(steps_per_period=40, method=method))
    first = samples.iloc[0]
    assert (first.t, first.x, first.v, first.a, first.P) == (0.0, 0.0, 0.0, 0.0, 0.0)
    # v = 0 and a = 0 at t = 0: law (4) picks 2 h1 (spec section 2)
    assert samples.coef.iloc[0] == 2.0 and samples.coef.iloc[1] == 2.0
    assert not samples.crossing.iloc[1]


@pytest.mark.parametrize("method", ["conventional", "improved"])
def test_a_start_by_the_force_changes_the_first_coefficient_only_where_law_4_differs(method):
    # catches the start option being ignored, or applied beyond the first pass
    rest = Case(steps_per_period=40, method=method)
    by_force, by_law = simulate(rest, "force"), simulate(rest)
    # from rest at t = 0 the force turns forward: 2 h2, where law (4) gives 2 h1
    assert by_force.coef.iloc[0] == 0.2 and by_law.coef.iloc[0] == 2.0
    # every later step's coefficient is law (4)'s at its start, in both runs
    for run in (by_force, by_law):
        v, a, coef = run.v.to_numpy(), run.a.to_numpy(), run.coef.to_numpy()
        by_rule = np.where(forward_phase(v[:-1], a[:-1]), 0.2, 2.0)
        assert (coef[2:] == by_rule[1:]).all()
    assert by_force.coef.iloc[1] == 0.2 and by_law.coef.iloc[1] == 2.0
    # a moving start: law (4) and the direction from rest agree, bit for bit
    moving = Case(model=ModelParams(v0=0.3), steps_per_period=40, method=method)
    pd.testing.assert_frame_equal(simulate(moving, "force"), simulate(moving))


def test_improved_reduced_steps_follow_eqs_9_to_12():
    case = Case(steps_per_period=40, method="improved")
    p, T = case.model, case.time_step
    samples = simulate(case)
    rows = np.flatnonzero(samples.crossing.to_numpy())
    # one reduced step at each sign change of the exact solution
    assert len(rows) == len(solve_exact(p, case.t_end).switch_times)
    anchor_row, anchor = 0, 0.0  # full steps end at anchor + k T after each zero of v
    for i in rows:
        prev, here = samples.iloc[i - 1], samples.iloc[i]
        c = here.coef
        full_end = anchor + (i - anchor_row) * T  # the end of the full step it replaces
        assert full_end == pytest.approx(prev.t + T, rel=1e-14)
        force1 = p.f * math.sin(p.omega * full_end)
        x1, v1, a1 = newmark_step(prev.x, prev.v, prev.a, T, c, force1)
        assert prev.v * v1 < 0
        Tr = -prev.v / (v1 - prev.v) * T
        assert here.t == prev.t + Tr
        assert here.x == prev.x + (x1 - prev.x) * Tr / T
        assert here.v == 0.0
        assert here.a == prev.a + (a1 - prev.a) * Tr / T
        # v0 = 0 never triggers a reduced step: the next step is a full one
        after = samples.iloc[i + 1]
        assert not after.crossing
        assert after.t - here.t == pytest.approx(T, rel=1e-12)
        anchor_row, anchor = i, here.t


def test_no_sign_change_survives_between_improved_samples():
    samples = simulate(Case(steps_per_period=40, method="improved", periods=30))
    v = samples.v.to_numpy()
    assert not np.any(v[:-1] * v[1:] < 0)


def test_conventional_takes_only_full_steps():
    case = Case(steps_per_period=40, method="conventional")
    samples = simulate(case)
    assert not samples.crossing.any()
    assert len(samples) == round(case.t_end / case.time_step) + 1
    assert np.allclose(np.diff(samples.t), case.time_step, rtol=1e-9, atol=0)
    v = samples.v.to_numpy()
    assert np.count_nonzero(v[:-1] * v[1:] < 0) == len(
        solve_exact(case.model, case.t_end).switch_times
    )


@pytest.mark.parametrize("method", ["conventional", "improved"])
@pytest.mark.parametrize("T, periods", [(0.3, 2.5), (0.05, 1.0), (PERIOD / 7, 3.0)])
def test_last_sample_is_at_t_end(method, T, periods):
    case = Case(T=T, method=method, periods=periods)
    samples = simulate(case)
    t = samples.t.to_numpy()
    assert t[-1] == case.t_end
    steps = np.diff(t)
    assert np.all(steps > 0)
    assert np.all(steps <= T * (1 + 1e-9))
    reduced = samples.crossing.to_numpy()[1:]
    # every step is T long except reduced steps and the last one
    assert np.allclose(steps[:-1][~reduced[:-1]], T, rtol=1e-9, atol=0)


def test_columns_and_derived_values():
    samples = simulate(Case(steps_per_period=40, method="improved"))
    assert list(samples.columns) == ["t", "x", "v", "a", "va", "P", "coef", "crossing"]
    assert [str(d) for d in samples.dtypes] == ["float64"] * 7 + ["bool"]
    assert np.array_equal(samples.va, samples.v * samples.a)
    assert np.array_equal(samples.P, np.sin(samples.t) - samples.a)
    # for Newmark, P equals the coefficient used times v, up to rounding
    regular = ~samples.crossing
    assert np.allclose(samples.P[regular], (samples.coef * samples.v)[regular], atol=1e-14)


def _errors(method, steps, exact):
    case = Case(steps_per_period=steps, method=method)
    return compute_metrics(simulate(case), case, exact)


@pytest.fixture(scope="module")
def paper_exact():
    return solve_exact(ModelParams(), 10 * PERIOD)


def test_improved_converges_at_second_order(paper_exact):
    steps = [160, 320, 640, 1280]
    metrics = [_errors("improved", n, paper_exact) for n in steps]
    x_err = np.array([m["max_abs_x_error"] for m in metrics])
    force = np.array([m["force_error_origin"] for m in metrics])
    startup = np.array([m["force_error_startup"] for m in metrics])
    # second order: each halving of T divides the errors by about 4; the
    # measured ratios are 3.96-4.12 (x) and 3.98-4.0 (start-up). The residual
    # at the switches depends on where a switch falls inside its step: its
    # ratios are 4.94, 3.20, 4.02, and its least-squares slope is 2.0.
    assert np.all((x_err[:-1] / x_err[1:] > 3.5) & (x_err[:-1] / x_err[1:] < 4.6))
    assert np.all((startup[:-1] / startup[1:] > 3.5) & (startup[:-1] / startup[1:] < 4.6))
    assert np.all((force[:-1] / force[1:] > 2.5) & (force[:-1] / force[1:] < 6.0))
    T = PERIOD / np.array(steps)
    assert 1.8 < np.polyfit(np.log(T), np.log(force), 1)[0] < 2.2
    # and force_error_startup ~ C T^2 with one constant across the range
    constants = startup / T**2
    assert constants.max() / constants.min() < 1.15


def test_conventional_converges_but_force_error_stalls(paper_exact):
    # measured, not assumed: x errors fall irregularly (ratio 2.2-8 per
    # halving) and the force error stalls wherever a crossing lands late in
    # a step; what holds throughout is convergence and a larger force error
    # than the improved method at the same T.
    for n in (40, 80, 160, 320):
        conventional = _errors("conventional", n, paper_exact)
        improved = _errors("improved", n, paper_exact)
        assert conventional["force_error_origin"] > 5 * improved["force_error_origin"]
    x_err = [_errors("conventional", n, paper_exact)["max_abs_x_error"] for n in (40, 320, 2560)]
    assert x_err[0] > x_err[1] > x_err[2]


def reference_samples(case):
    """The spec's loop written plainly on top of newmark_step."""
    p, T, t_end = case.model, case.time_step, case.t_end
    t, x, v = 0.0, p.x0, p.v0
    a = p.f * math.sin(0.0) - friction_coefficient(p, v, p.f * math.sin(0.0)) * v
    rows = [(t, x, v, a, friction_coefficient(p, v, a), False)]
    anchor, k = 0.0, 0  # the k-th full step after a zero of v (or the start) ends at anchor + k T
    while t < t_end:
        c = friction_coefficient(p, v, a)
        final = t > t_end - T - MERGE_FRACTION * T
        s = t_end - t if final else T
        t1 = t + s if final else anchor + (k + 1) * T
        x1, v1, a1 = newmark_step(x, v, a, s, c, p.f * math.sin(p.omega * t1))
        crossed = case.method == "improved" and (v < 0 < v1 or v > 0 > v1)
        k += 1
        if crossed:
            Tr = -v / (v1 - v) * s
            t1, x1, v1, a1 = t + Tr, x + (x1 - x) * Tr / s, 0.0, a + (a1 - a) * Tr / s
            anchor, k = t1, 0
        elif final:
            t1 = t_end
        rows.append((t1, x1, v1, a1, c, crossed))
        t, x, v, a = t1, x1, v1, a1
    t, x, v, a, coef, crossing = map(np.array, zip(*rows, strict=True))
    return samples_frame(p, t, x, v, a, coef, crossing)


@pytest.mark.parametrize("method", ["conventional", "improved"])
@pytest.mark.parametrize(
    "overrides",
    [
        {"steps_per_period": 40},
        {"steps_per_period": 80, "periods": 3.3},
        {"T": 0.37, "model": {"f": -1.2, "v0": 0.8, "x0": 0.1, "h1": 0.4, "h2": 1.5}},
        {"T": 0.05, "model": {"h1": 0.0, "h2": 0.0, "omega": 2.5}},
    ],
)
def test_step_loop_matches_the_spec_loop_bit_for_bit(method, overrides):
    case = Case(method=method, **overrides)
    assert simulate(case).equals(reference_samples(case))


def test_same_input_same_numbers():
    case = Case(steps_per_period=80, method="improved")
    assert simulate(case).equals(simulate(case))


@settings(max_examples=examples(60), deadline=None, derandomize=True)
@given(
    steps=st.one_of(st.integers(1, 2000), st.floats(0.5, 2000.0)),
    periods=st.one_of(st.integers(1, 50).map(float), st.floats(0.01, 50.0)),
)
def test_the_step_count_of_the_limits_is_the_loops(steps, periods):
    # the limit on steps counts them as the loop takes them, merge rule included
    step = {"steps_per_period": steps} if isinstance(steps, int) else {"T": 2 * math.pi / steps}
    case = Case(method="conventional", periods=periods, **step)
    assert len(simulate(case)) - 1 == full_steps(case.t_end, case.time_step)
