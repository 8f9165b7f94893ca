import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from quickloop import examples
from reference_ivp import solve_ivp_reference

from piperobot.config import ModelParams
from piperobot.numerics.exact import exact_samples, solve_exact

PERIOD = 2 * math.pi


def test_paper_switch_times_and_drift(paper_params):
    solution = solve_exact(paper_params, 200 * PERIOD)
    assert solution.switch_times[:2] == pytest.approx([4.8925, 6.7221], abs=5e-5)
    x, _, _ = solution(np.array([199 * PERIOD, 200 * PERIOD]))
    assert x[1] - x[0] == pytest.approx(3.4356, abs=5e-5)
    # forward first: the motion starts with c = 2 h2 (spec section 5)
    assert solution.coefs[0] == pytest.approx(2 * paper_params.h2)


# Damping is kept away from 0 here: with h = 0 the velocity can touch zero
# without crossing, which solve_ivp's event detection reports as a switch.
# Those cases have closed forms and are tested on their own below.
finite = dict(allow_nan=False, allow_infinity=False)
params_strategy = st.builds(
    ModelParams,
    omega=st.floats(0.3, 3.0, **finite),
    f=st.floats(-2.0, 2.0, **finite).filter(lambda f: abs(f) > 0.05),
    h1=st.floats(0.05, 2.0, **finite),
    h2=st.floats(0.05, 2.0, **finite),
    x0=st.floats(-1.0, 1.0, **finite),
    v0=st.one_of(st.just(0.0), st.floats(-1.0, 1.0, **finite)),
)


def _matches_solve_ivp(p):
    t_end = 4 * p.period
    t_eval = np.linspace(0.0, t_end, 97)
    switches_ref, x_ref, v_ref = solve_ivp_reference(p, t_end, t_eval)
    solution = solve_exact(p, t_end)
    x, v, _ = solution(t_eval)
    # rtol 1e-11 per phase accumulates over a few dozen phases; 1e-8 scaled
    # by the size of the motion leaves a wide margin yet catches a missed or
    # misplaced switch, which shows at the 1e-3 level.
    scale = 1.0 + np.max(np.abs(x_ref)) + np.max(np.abs(v_ref))
    assert np.max(np.abs(x - x_ref)) <= 1e-8 * scale
    assert np.max(np.abs(v - v_ref)) <= 1e-8 * scale
    assert len(solution.switch_times) == len(switches_ref)
    assert np.allclose(solution.switch_times, switches_ref, rtol=0, atol=1e-8 * scale)


@settings(
    max_examples=examples(150),
    deadline=None,
    derandomize=True,
    suppress_health_check=[HealthCheck.too_slow],
)
@given(p=params_strategy)
def test_exact_matches_solve_ivp(p):
    _matches_solve_ivp(p)


@pytest.mark.parametrize(
    "p",
    [
        ModelParams(),
        ModelParams(omega=2.0, f=-1.5, h1=0.3, h2=0.7, x0=0.5, v0=0.4),
        ModelParams(omega=0.5, f=2.0, h1=5.0, h2=0.0, v0=-1.0),
    ],
)
def test_satisfies_equation_between_switches(p):
    solution = solve_exact(p, 6 * p.period)
    switches = solution.switch_times
    assert len(switches) > 0
    # v = 0 at each switch, and v changes sign there
    _, v_switch, _ = solution(switches)
    assert np.max(np.abs(v_switch)) <= 1e-14
    delta = 1e-6
    _, v_before, _ = solution(switches - delta)
    _, v_after, _ = solution(switches + delta)
    assert np.all(v_before * v_after < 0)
    # eq (1) by central differences of x, away from the switches
    h = 1e-4
    t = np.linspace(h, 6 * p.period - h, 2000)
    t = t[np.min(np.abs(t[:, None] - switches[None, :]), axis=1) > 4 * h]
    x_minus, x_mid, x_plus = (solution(t + d)[0] for d in (-h, 0.0, h))
    v_fd = (x_plus - x_minus) / (2 * h)
    a_fd = (x_plus - 2 * x_mid + x_minus) / h**2
    c = np.where(v_fd > 0, 2 * p.h2, 2 * p.h1)
    residual = a_fd + c * v_fd - p.f * np.sin(p.omega * t)
    # second differences with h = 1e-4: truncation ~h^2, rounding ~eps*|x|/h^2
    assert np.max(np.abs(residual)) <= 1e-5 * (1 + np.max(np.abs(x_mid)))
    # central difference of x: error h^2/6 |x'''|, where x''' = f w cos(wt) - c a
    # is of order c^2 |v| + |f| w in the stiff phases
    _, v, _ = solution(t)
    c_max = 2 * max(p.h1, p.h2)
    assert np.max(np.abs(v - v_fd)) <= h**2 * (1 + c_max**2) * (1 + abs(p.f))


@pytest.mark.parametrize("c", [0.5, 2.0])
def test_equal_coefficients_reduce_to_linear_closed_form(c):
    w, f, x0, v0 = 1.3, 0.8, 0.2, -0.6
    p = ModelParams(omega=w, f=f, h1=c / 2, h2=c / 2, x0=x0, v0=v0)
    t = np.linspace(0.0, 8 * p.period, 500)
    # x = C1 + C2 exp(-c t) + A sin wt + B cos wt, with constants from x0, v0
    amp_sin = -f / (w**2 + c**2)
    amp_cos = -f * c / (w * (w**2 + c**2))
    c2 = -(v0 - amp_sin * w) / c
    c1 = x0 - c2 - amp_cos
    x_linear = c1 + c2 * np.exp(-c * t) + amp_sin * np.sin(w * t) + amp_cos * np.cos(w * t)
    x, _, _ = solve_exact(p, t[-1])(t)
    assert np.max(np.abs(x - x_linear)) <= 1e-12 * (1 + np.max(np.abs(x_linear)))


def test_touching_zero_is_not_a_switch():
    # h2 = 0 from rest: v = 1 - cos t touches zero every period, never crosses
    p = ModelParams(h2=0.0)
    solution = solve_exact(p, 20 * PERIOD)
    assert len(solution.switch_times) == 0
    t = np.linspace(0, 20 * PERIOD, 3001)
    x, v, _ = solution(t)
    assert np.max(np.abs(x - (t - np.sin(t)))) <= 1e-12 * t[-1]


def test_negative_forcing_mirrors_the_motion():
    p = ModelParams(f=1.0, h1=1.0, h2=0.1, x0=0.3, v0=0.2)
    mirrored = ModelParams(f=-1.0, h1=0.1, h2=1.0, x0=-0.3, v0=-0.2)
    t = np.linspace(0, 10 * PERIOD, 1001)
    x, v, _ = solve_exact(p, t[-1])(t)
    xm, vm, _ = solve_exact(mirrored, t[-1])(t)
    assert np.max(np.abs(x + xm)) <= 1e-12 * (1 + np.max(np.abs(x)))
    assert np.max(np.abs(v + vm)) <= 1e-12


def test_no_damping_is_free_forced_motion():
    p = ModelParams(h1=0.0, h2=0.0, v0=0.5, x0=1.0, omega=2.0)
    t = np.linspace(0, 5 * p.period, 400)
    x, v, _ = solve_exact(p, t[-1])(t)
    w = p.omega
    assert np.allclose(x, 1.0 + 0.5 * t + (t - np.sin(w * t) / w) / w, rtol=0, atol=1e-12)


def test_exact_samples_hold_every_switch(paper_params):
    solution = solve_exact(paper_params, 3 * PERIOD)
    samples = exact_samples(solution, 50)
    assert list(samples.columns) == ["t", "x", "v", "a", "va", "P", "coef", "crossing"]
    assert np.array_equal(samples.loc[samples.crossing, "t"].to_numpy(), solution.switch_times)
    assert (samples.loc[samples.crossing, "v"] == 0.0).all()
    assert samples.t.iloc[-1] == 3 * PERIOD
    assert np.all(np.diff(samples.t) > 0)
