import math

import numpy as np
import pytest
from hypothesis import event, given, settings
from hypothesis import strategies as st
from quickloop import examples

from piperobot.config import ModelParams
from piperobot.numerics.exact import solve_exact
from piperobot.numerics.model import rest_direction
from piperobot.numerics.phases import (
    EPS,
    FLOATS,
    Moving,
    Phase,
    bracket_end,
    next_switch,
    past_start,
    phase_ends,
    touch_band,
)
from piperobot.numerics.steady import last_switches_batch

finite = dict(allow_nan=False, allow_infinity=False, allow_subnormal=False)
# A phase starts where the engine starts one: at a switch (v0 = 0, any t0),
# or with any v0 at the start of a run or of a period (t0 a multiple of P,
# where the forcing is zero). A tiny v0 at a time of nonzero forcing is no
# start any caller makes: there the floats driver may take the start itself
# for the end (g(t0) is within rounding of zero), where the arrays find the
# later one.
phases = st.tuples(
    st.floats(0.05, 20.0),  # omega
    st.one_of(st.floats(-50.0, 50.0, **finite), st.just(0.0)),  # f
    st.one_of(st.floats(0.0, 100.0), st.integers(0, 30)),  # t0, or t0 / P where an int
    st.one_of(st.floats(0.0, 50.0, **finite), st.just(0.0)),  # |v0| at a period's start
    st.one_of(st.floats(0.0, 10.0), st.just(0.0)),  # c
    st.sampled_from([-1.0, 1.0]),  # sign
    st.floats(0.1, 3.0),  # (t_end - t0) / P
).map(
    lambda r: (
        r[0],
        r[1],
        *((r[2] * 2 * math.pi / r[0], r[3]) if isinstance(r[2], int) else (r[2], 0.0)),
        *r[4:],
    )
)


@settings(derandomize=True, max_examples=examples(300), deadline=None)
@given(st.lists(phases, min_size=1, max_size=8))
def test_the_engine_on_floats_and_on_arrays_finds_the_same_ends(rows):
    # one code, two arithmetics (math for floats, numpy for arrays): the same
    # brackets and roots to rounding. A root moves by the rounding of g over
    # |g'| = |a|; g is known to a few ulps of its scale (1e3 below), t to a
    # few ulps of itself.
    columns = [np.array(column) for column in zip(*rows, strict=True)]
    omega, f, t0, speed, c, sign, length = columns
    # at rest the sign is the direction from rest, as every caller takes it
    rest = rest_direction(f, omega, t0)
    sign = np.where((speed == 0.0) & (rest != 0.0), np.sign(rest), sign)
    v0 = sign * speed
    t_end = t0 + length * 2 * math.pi / omega
    on_arrays = phase_ends(Moving.of(omega, f, t0, v0, c, sign), t_end)
    for i in range(len(rows)):
        p = ModelParams(omega=omega[i], f=f[i], h1=c[i] / 2, h2=c[i] / 2)
        phase = Phase(float(t0[i]), 0.0, float(v0[i]), int(sign[i]), float(c[i]))
        on_floats = next_switch(p, phase, float(t_end[i]))
        assert (on_floats is None) == np.isnan(on_arrays[i]), rows[i]
        event("a switch" if on_floats is not None else "no switch")
        if on_floats is None:
            continue
        assert t0[i] <= on_floats <= t_end[i]
        scale = abs(v0[i]) + abs(f[i]) / omega[i]
        a = abs(f[i] * math.sin(omega[i] * on_floats))
        # below the normal floats g carries an absolute rounding of 2**-1074 too
        rounding = 1e3 * max(EPS * scale, 2.0**-1074)
        # a simple root moves by rounding / |g'|; a near-double one (g' = a ~ 0)
        # by sqrt(2 rounding / |g''|), g'' ~ f w cos(wt): scale-free bounds, so a
        # tiny model (f = 1e-300) is held as tightly as f = 1
        curvature = abs(f[i] * omega[i] * math.cos(omega[i] * on_floats))
        simple = rounding / a if a > 0 else math.inf
        double = math.sqrt(2 * rounding / curvature) if curvature > 0 else math.inf
        tolerance = 16 * math.ulp(on_floats) + min(simple, double)
        assert abs(on_floats - on_arrays[i]) <= tolerance, (rows[i], on_floats, on_arrays[i])


def test_bracket_end_is_one_rule_on_floats_and_arrays():
    # undamped forward phase from rest at t0 = 0: v = (f/w)(1 - cos wt) >= 0
    # for f = 1, back at 0 at t = P (a touch); for f = -1 it is negative at
    # once, and the bracket is the first half period
    for f, expected in ((1.0, False), (-1.0, True)):
        args = (1.0, f, 0.0, 0.0, 0.0, 1.0)
        found, lo, hi, _, _ = bracket_end(Moving.of(*args, lib=FLOATS), 2 * math.pi, FLOATS)
        arrays = Moving.of(*(np.array([value]) for value in args))
        found_a, lo_a, hi_a, _, _ = bracket_end(arrays, np.array([2 * math.pi]))
        assert bool(found) is expected and found_a.tolist() == [expected]
        if expected:
            assert (lo, hi) == (0.0, math.pi) == (lo_a[0], hi_a[0])


@settings(derandomize=True, max_examples=examples(40), deadline=None)
@given(
    omega=st.floats(0.05, 5.0),
    f=st.floats(-3.0, 3.0).filter(lambda f: abs(f) > 0.01),
    damping=st.floats(0.0, 200.0),  # h / omega: phases from slow to far faster than P
    ratio=st.floats(0.0, 1.0),
    v0=st.floats(-2.0, 2.0),
)
def test_no_switch_is_missed(omega, f, damping, ratio, v0):
    # between its switches the velocity keeps its phase's sign, to rounding,
    # at every time of a dense grid: no sign change went unseen, however
    # short the phase's exponential against the half period it is bracketed on
    h1 = damping * omega
    p = ModelParams(omega=omega, f=f, h1=h1, h2=ratio * h1, v0=v0)
    solution = solve_exact(p, 3 * p.period)
    t = np.linspace(0.0, solution.t_end, 20001)
    _, v, _ = solution(t)
    i = solution.phase_index(t)
    scale = abs(v0) + 2 * abs(f) / omega
    assert np.all(solution.signs[i] * v >= -1e3 * EPS * scale)
    assert np.array_equal(solution.signs[1:], -solution.signs[:-1])
    event(f"{min(len(solution.switch_times), 6)} switches")


@pytest.mark.parametrize("h", [0.0, 0.5])
def test_last_switches_tell_the_directions_apart_when_h1_equals_h2(h):
    # with h1 = h2 the two phases share their coefficient: the direction is
    # the phase's sign, not a comparison of coefficients (which took every
    # switch for one into the backward phase)
    p = ModelParams(h1=h, h2=h, f=-3.0, v0=0.2, omega=0.8)
    solution = solve_exact(p, 20 * p.period)
    assert len(solution.switch_times) >= 4
    into = solution.signs[1:]
    backward, forward = solution.last_switches()
    assert backward == solution.switch_times[into < 0][-1]
    assert forward == solution.switch_times[into > 0][-1]
    assert np.array_equal(solution.coefs, np.where(solution.signs > 0, 2 * p.h2, 2 * p.h1))
    batch = np.array(last_switches_batch([p], 20))[:, 0]
    np.testing.assert_allclose(batch, [backward, forward], rtol=1e-12)


def test_touch_band_is_the_noise_of_the_velocity_terms():
    ph = Moving.of(1.0, 2.0, 0.0, -3.0, 0.0, -1.0, lib=FLOATS)
    assert touch_band(ph, 5.0, FLOATS) == 64 * EPS * (3.0 + 2 * 2.0)
    # the start's term decays with the phase, the forced one stays
    damped = Moving.of(1.0, 2.0, 0.0, -3.0, 1e3, -1.0, lib=FLOATS)
    forced = 4.0 / math.sqrt(1e6 + 1.0)
    assert touch_band(damped, 0.0, FLOATS) == pytest.approx(64 * EPS * (3.0 + forced))
    assert touch_band(damped, 1.0, FLOATS) == pytest.approx(64 * EPS * forced)


def test_a_crossing_of_the_forced_motion_is_not_hidden_by_the_start():
    # h1 / w = 1e9 from v0 = -2.7: the start's velocity dies within 1e-9 of
    # a period, the forced one, (f/c) sin(wt - lag), crosses zero just after
    # each zero of the force and is only f w / c^2 there: far below the
    # rounding of v0, far above that of the forced motion. Every half period
    # holds a switch (a band kept at v0's size once hid them all)
    p = ModelParams(omega=1.0, f=3.0, h1=1e9, h2=5e8, v0=-2.7)
    solution = solve_exact(p, 3 * p.period)
    assert len(solution.switch_times) >= 5
    t = np.linspace(0.0, solution.t_end, 20001)
    _, v, _ = solution(t)
    assert np.all(solution.signs[solution.phase_index(t)] * v >= -1e-3 * p.f / (2 * p.h1))


def test_a_phase_that_ends_at_its_start_ends_one_unit_later_on_floats_and_arrays():
    t0 = 1e6
    assert past_start(t0, t0, 3, FLOATS) == (math.nextafter(t0, math.inf), 4)
    assert past_start(t0 + 1.0, t0, 3, FLOATS) == (t0 + 1.0, 0)
    ends, stalled = past_start(
        np.array([t0, t0 + 1.0, math.nan]), np.full(3, t0), np.array([3.0, 3.0, 3.0])
    )
    assert ends[0] == math.nextafter(t0, math.inf) and ends[1] == t0 + 1.0
    assert math.isnan(ends[2])  # no end: passes, and resets the count
    assert stalled.tolist() == [4.0, 0.0, 0.0]
