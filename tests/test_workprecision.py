"""Work-precision: the event recipe against the exact solution, the counts, the frames, config."""

import math

import numpy as np
import pandas as pd
import pytest
from pydantic import ValidationError
from scipy.integrate import solve_ivp

from piperobot.config import Case, ModelParams, PipelineConfig, WorkPrecisionStudy
from piperobot.metrics import common_grid, grid_x_error
from piperobot.numerics.batch import drift_last_period_batch
from piperobot.numerics.cvode import cvode_solve
from piperobot.numerics.exact import solve_exact
from piperobot.numerics.ivp import ivp_solve, rest_direction
from piperobot.numerics.methods import simulate
from piperobot.numerics.model import forcing, friction_coefficient
from piperobot.studies.workprecision import (
    COST_COLUMNS,
    DIMENSION,
    REACH_COLUMNS,
    SEARCH_COLUMNS,
    TIMING_COLUMNS,
    cheapest_to_reach,
    cpu_name,
    events_at_cost,
    gather_workprecision,
    newmark_search,
    part_description,
    startup_pair,
    workprecision_cost,
    workprecision_part,
    workprecision_settings,
    workprecision_study,
)

P = ModelParams()
T_END = 10 * P.period
TIGHT = 1e-8
COUNTS = ["nfev", "njev_x_dim", "nlu", "n_event_calls", "rhs_calls", "n_steps", "n_points"]
SMALL = WorkPrecisionStudy(
    periods=2,
    steps_per_period=[20, 40],
    rtol=[1e-3, 1e-5],
    solvers=["RK45", "Radau", "LSODA"],
    cvode=[],
    batch_cases=3,
    batch_max_steps_per_period=20,
)


@pytest.fixture(scope="module")
def exact():
    return solve_exact(P, T_END)


@pytest.fixture(scope="module")
def tight_rk45():
    return ivp_solve(P, T_END, "RK45", TIGHT, TIGHT * 1e-3, events=True)


@pytest.fixture(scope="module")
def small_cost():
    return workprecision_cost(SMALL, P)


def test_scipy_does_not_skip_an_event_at_the_start():
    # why ivp_solve masks the event at a segment's start: from rest, g = v = 0
    # at t0 and the first step's sign change is found at t0 itself
    def at_rest(t, y):
        return y[1]

    at_rest.terminal = True
    sol = solve_ivp(lambda t, y: [y[1], math.sin(t)], (1.0, 3.0), [0.0, 0.0], events=at_rest)
    assert sol.status == 1 and sol.t_events[0][0] == 1.0


def test_event_located_rk45_agrees_with_the_exact_solution(tight_rk45, exact):
    run = tight_rk45
    x_exact, v_exact, _ = exact(run.t)
    # each step keeps its local error below atol + rtol |y|; in this damped
    # motion the error over 10 periods stays on that scale (|x| <= 35)
    assert np.max(np.abs(run.x - x_exact)) <= TIGHT * np.max(np.abs(x_exact))
    drift_exact = exact(T_END)[0] - exact(T_END - P.period)[0]
    assert abs(run.drift - drift_exact) <= TIGHT * abs(drift_exact)
    # a switch is where v = 0: its time is off by the velocity error over |a|
    switches = exact.switch_times
    assert len(run.switches) == len(switches) == 19
    v_tolerance = TIGHT * np.max(np.abs(v_exact)) + TIGHT * 1e-3
    a_at_switch = np.abs(forcing(P, switches))
    assert np.all(np.abs(run.switches - switches) <= 10 * v_tolerance / a_at_switch)


def test_restarted_segments_start_with_the_law_4_coefficient(tight_rk45, exact):
    run = tight_rk45
    at_rest = [friction_coefficient(P, 0.0, float(forcing(P, t))) for t in run.switches]
    assert run.segment_coefficients[1:].tolist() == at_rest
    assert set(at_rest) == {2 * P.h1, 2 * P.h2}
    # at t = 0 the acceleration is 0: the forcing's derivative picks the
    # forward phase, the exact solution's first phase
    assert rest_direction(P, 0.0) == P.f * P.omega > 0
    assert run.segment_coefficients[0] == exact.coefs[0] == 2 * P.h2


def test_no_event_run_holds_one_segment_and_switches_inside_steps():
    run = ivp_solve(P, T_END, "RK45", 1e-4, 1e-7, events=False)
    assert len(run.segment_coefficients) == 1 and run.switches.size == 0
    assert run.n_event_calls == 0
    assert np.count_nonzero(np.diff(np.sign(run.v[1:]))) == 19


def test_without_events_switches_are_located_worse_and_loose_tolerances_err_more(exact):
    """Measured before asserting (paper model, 10 periods, RK45, atol = rtol * 1e-3).

    At rtol 1e-8 the event times are 4.5e-9 from the exact switches; without
    events a switch is only known between two step points (found by linear
    interpolation of v), 3.6e-8 off. At rtol 1e-4 the no-event run's
    displacement error is 0.0115 against 3.2e-4 with events: its steps cross
    the kink of the right-hand side at v = 0, where the embedded error
    estimate, which assumes a smooth solution, misjudges the step. At rtol
    1e-8 and below, the displacement errors of the two agree within a
    factor of two (and DOP853, LSODA and Radau do better without events
    there, their restarts starting from the dense output's state), so this
    test does not claim more.
    """
    study = WorkPrecisionStudy(
        steps_per_period=[20], rtol=[1e-4, TIGHT], solvers=["RK45"], batch_cases=0
    )
    rows = workprecision_cost(study, P)
    ivp = rows[rows["integrator"] == "solve_ivp"].set_index(["events", "rtol"])
    assert (
        ivp.loc[(False, TIGHT), "switch_time_error"]
        > 2 * ivp.loc[(True, TIGHT), "switch_time_error"]
    )
    assert ivp.loc[(False, 1e-4), "max_abs_x_error"] > 2 * ivp.loc[(True, 1e-4), "max_abs_x_error"]


def test_cost_has_one_row_per_setting_with_positive_integer_counts(small_cost):
    assert tuple(small_cost.columns) == COST_COLUMNS
    assert len(small_cost) == len(workprecision_settings(SMALL)) == 2 * 2 + 1 + 3 * 2 * 2
    for name in [*COUNTS, "n_segments", "n_switches"]:
        assert small_cost[name].dtype.kind == "i", name
    assert (small_cost[["nfev", "rhs_calls", "n_steps", "n_points", "n_segments"]] > 0).all().all()
    ivp = small_cost[small_cost["integrator"] == "solve_ivp"]
    assert (ivp["n_event_calls"][ivp["events"]] > 0).all()
    assert (ivp["n_event_calls"][~ivp["events"]] == 0).all()
    assert (ivp["n_segments"][~ivp["events"]] == 1).all()
    np.testing.assert_allclose(ivp["atol"], ivp["rtol"] * 1e-3, rtol=1e-15)


def test_solvers_count_their_jacobians_as_documented(small_cost):
    ivp = small_cost[small_cost["integrator"] == "solve_ivp"]
    explicit, radau = ivp[ivp["method"] == "RK45"], ivp[ivp["method"] == "Radau"]
    assert (explicit[["njev_x_dim", "nlu"]] == 0).all().all()
    assert (explicit["rhs_calls"] == explicit["nfev"]).all()
    # Radau's nfev leaves out its finite-difference Jacobians: 2 calls each
    # at least (one per column), more where scipy refines a column
    assert (radau["njev_x_dim"] > 0).all() and (radau["nlu"] > 0).all()
    assert (radau["rhs_calls"] >= radau["nfev"] + radau["njev_x_dim"]).all()
    lsoda = ivp[ivp["method"] == "LSODA"]
    assert (lsoda["rhs_calls"] == lsoda["nfev"]).all()


def test_newmark_counts_one_force_evaluation_a_step(small_cost):
    newmark = small_cost[small_cost["integrator"] != "solve_ivp"]
    for row in newmark.itertuples():
        case = Case(steps_per_period=int(row.steps_per_period), method=row.method, periods=2)
        n_steps = len(simulate(case)) - 1
        assert row.nfev == row.rhs_calls == row.n_steps == n_steps == row.n_points - 1
        assert row.njev_x_dim == row.nlu == row.n_event_calls == 0


def test_batch_rows_repeat_the_single_run_with_the_batch_drift(small_cost):
    batch = small_cost[small_cost["integrator"] == "newmark-batch"]
    assert batch["steps_per_period"].tolist() == [20.0] and batch["batch_cases"].tolist() == [3]
    single = small_cost[
        (small_cost["integrator"] == "newmark")
        & (small_cost["method"] == "improved")
        & (small_cost["steps_per_period"] == 20)
    ]
    for name in ["max_abs_x_error", *COUNTS]:
        assert batch[name].iloc[0] == single[name].iloc[0]
    drift = drift_last_period_batch([Case(steps_per_period=20, periods=2)])[0]
    assert batch["drift"].iloc[0] == pytest.approx(single["drift"].iloc[0], rel=1e-12)
    assert batch["drift"].iloc[0] == drift


def test_drift_error_is_relative_to_the_exact_drift(small_cost):
    expected = (small_cost["drift"] - small_cost["drift_exact"]) / small_cost["drift_exact"]
    np.testing.assert_array_equal(small_cost["drift_rel_error"], expected)
    assert small_cost["drift_exact"].nunique() == 1


def test_timings_only_when_asked():
    quick = WorkPrecisionStudy(
        periods=1, steps_per_period=[20], rtol=[1e-3], solvers=["RK45"], batch_cases=2
    )
    assert set(workprecision_study(quick, P)) == {"cost", "search", "reach", "startup"}
    timed = WorkPrecisionStudy.model_validate(quick.model_dump() | {"timing": True, "repeats": 2})
    frames = workprecision_study(timed, P)
    assert set(frames) == {"cost", "search", "reach", "startup", "timings", "reach_time"}
    timings = frames["timings"]
    assert tuple(timings.columns) == TIMING_COLUMNS and len(timings) == len(frames["cost"])
    assert (timings["cpu_seconds"] >= 0).all() and (timings["repeats"] == 2).all()
    expected = timings["cpu_seconds"] / timings["batch_cases"]
    np.testing.assert_array_equal(timings["cpu_seconds_per_case"], expected)
    assert (timings["cpu"] == cpu_name()).all() and cpu_name()


def test_cheapest_to_reach_takes_the_fewest_calls_among_the_settings_at_or_below(small_cost):
    reach = cheapest_to_reach(small_cost, "rhs_calls", targets=(1e-1, 1e-12))
    assert tuple(reach.columns) == REACH_COLUMNS
    assert len(reach) == 2 * small_cost["label"].nunique()
    for row in reach.itertuples():
        series = small_cost[small_cost["label"] == row.label]
        good = series[series["max_abs_x_error"] <= row.target]
        assert row.reached == (not good.empty)
        if row.reached:
            assert row.cost == good["rhs_calls"].min()
            chosen = good.loc[good["rhs_calls"].idxmin()]
            assert row.max_abs_x_error == chosen["max_abs_x_error"] <= row.target
        else:
            assert math.isnan(row.cost)
    # nothing of this small study reaches 1e-12
    assert not reach[reach["target"] == 1e-12]["reached"].any()


def test_config_defaults_and_place():
    study = PipelineConfig().studies.workprecision
    assert study == WorkPrecisionStudy()
    # the ladders reach 1e-6 (Newmark: about 14,000 steps per period) and
    # step rtol by half decades
    assert study.steps_per_period == [20 * 2**k for k in range(12)]
    assert study.rtol[::2] == [10.0**-k for k in range(2, 11)]
    assert study.rtol[1::2] == pytest.approx([10**-2.5 / 10**k for k in range(8)], rel=1e-3)
    assert study.grid_points == 20_001
    assert study.solvers == ["RK45", "DOP853", "LSODA", "Radau"]
    assert study.atol(1e-6) == pytest.approx(1e-9, rel=1e-15)
    assert (study.periods, study.batch_cases, study.repeats) == (10, 10_000, 3)
    assert study.timing is False


@pytest.mark.parametrize(
    "values",
    [
        {"solvers": ["Euler"]},
        {"solvers": []},
        {"rtol": []},
        {"rtol": [1e-15]},
        {"rtol": [1.0]},
        {"steps_per_period": []},
        {"steps_per_period": [400_000]},
        {"periods": 0.5},
        {"atol_factor": 0.0},
        {"batch_cases": -1},
        {"repeats": 0},
        {"timing": "yes"},
    ],
)
def test_bad_configs_are_rejected(values):
    with pytest.raises(ValidationError):
        WorkPrecisionStudy.model_validate(values)


def test_the_common_grid_holds_even_times_and_every_exact_switch(exact):
    grid = common_grid(exact, T_END, 1001)
    switches = exact.switch_times[exact.switch_times <= T_END]
    assert len(switches) > 5 and np.isin(switches, grid).all()
    assert np.isin(np.linspace(0.0, T_END, 1001), grid).all()
    assert grid[0] == 0.0 and grid[-1] == T_END and (np.diff(grid) > 0).all()


def test_a_solvers_dense_output_gives_its_own_points_and_a_larger_error_between(exact):
    run = ivp_solve(P, T_END, "RK45", 1e-3, 1e-6, events=True)
    np.testing.assert_allclose(run.x_at(run.t), run.x, rtol=0, atol=1e-12)
    grid = common_grid(exact, T_END)
    on_grid = float(np.max(np.abs(run.x_at(grid) - exact(grid)[0])))
    at_points = float(np.max(np.abs(run.x - exact(run.t)[0])))
    # about 126 steps over 10 periods: the error between the steps is the larger
    assert len(run.t) < 200 and on_grid > 1.05 * at_points


def test_newmarks_grid_error_is_scipys_cubic_hermite_of_the_samples(exact):
    from scipy.interpolate import CubicHermiteSpline

    samples = simulate(Case(steps_per_period=40, method="conventional", periods=10))
    t, x, v = (samples[name].to_numpy() for name in ("t", "x", "v"))
    grid = common_grid(exact, T_END)
    expected = np.max(np.abs(CubicHermiteSpline(t, x, v)(grid) - exact(grid)[0]))
    assert grid_x_error(samples, grid, exact(grid)[0]) == pytest.approx(expected, rel=1e-12)


def test_the_cost_scores_on_the_common_grid_and_keeps_the_error_at_the_points(small_cost):
    exact = solve_exact(P, 2 * P.period)
    grid = common_grid(exact, 2 * P.period, SMALL.grid_points)
    row = small_cost[small_cost["label"] == "RK45, events"].iloc[0]
    run = ivp_solve(P, 2 * P.period, "RK45", row["rtol"], row["atol"], events=True)
    assert row["max_abs_x_error"] == np.max(np.abs(run.x_at(grid) - exact(grid)[0]))
    assert row["max_abs_x_error_points"] == np.max(np.abs(run.x - exact(run.t)[0]))


SEARCHED = WorkPrecisionStudy(
    periods=2,
    steps_per_period=[10, 160, 1280],
    rtol=[1e-3],
    solvers=["RK45"],
    cvode=[],
    batch_cases=0,
)


@pytest.fixture(scope="module")
def searched():
    return workprecision_study(SEARCHED, P)


def test_the_search_finds_the_fewest_steps_that_reach_each_target(searched):
    exact = solve_exact(P, 2 * P.period)
    grid = common_grid(exact, 2 * P.period, SEARCHED.grid_points)

    def error(method, n):
        samples = simulate(Case(steps_per_period=n, method=method, periods=2))
        return grid_x_error(samples, grid, exact(grid)[0])

    reach = searched["reach"]
    newmark = reach[(reach["integrator"] == "newmark") & reach["reached"]]
    assert len(newmark) >= 4
    for row in newmark.itertuples():
        method = row.label.split()[0]
        n = int(row.steps_per_period)
        # every answer is a run that reaches the target, one step fewer does not
        assert error(method, n) == row.max_abs_x_error <= row.target < error(method, n - 1)
        assert row.cost == len(simulate(Case(steps_per_period=n, method=method, periods=2))) - 1
        assert row.cost <= row.ladder_cost
    # each probe is recorded once per target, with the error of its own run
    search = searched["search"]
    assert tuple(search.columns) == SEARCH_COLUMNS
    assert not search.duplicated(["method", "target", "steps_per_period"]).any()
    for probe in search.sample(5, random_state=0).itertuples():
        assert error(probe.method, int(probe.steps_per_period)) == probe.max_abs_x_error


def test_the_parts_joined_are_the_whole_study_in_order(searched):
    parts = [workprecision_part(SEARCHED, P, part) for part in SEARCHED.parts]
    assert [part["cost"]["label"].iloc[0] for part in parts] == [
        "conventional Newmark",
        "RK45, events",
    ]
    joined = gather_workprecision(SEARCHED, P, parts)
    for name in ("cost", "search", "reach"):
        pd.testing.assert_frame_equal(joined[name], searched[name])
    descriptions = {part_description(SEARCHED, P, part) for part in SEARCHED.parts}
    assert len(descriptions) == 2


def test_the_start_up_pair_differs_in_the_first_step_only(exact):
    # catches the pair run alike (no start-up difference) or scored off the common grid
    pair = startup_pair(WorkPrecisionStudy(), P)
    assert pair[["steps_per_period", "start"]].values.tolist() == [
        [40, "law"],
        [40, "force"],
        [80, "law"],
        [80, "force"],
    ]
    study = WorkPrecisionStudy()
    grid = common_grid(exact, study.periods * P.period, study.grid_points)
    for row in pair.itertuples():
        case = Case(steps_per_period=row.steps_per_period, method="improved", periods=10)
        samples = simulate(case, row.start)
        assert row.max_abs_x_error == grid_x_error(samples, grid, exact(grid)[0])
    law, force = (pair[pair["start"] == s].set_index("steps_per_period") for s in ("law", "force"))
    # from rest, the forward start is nearer the exact motion (which starts forward)
    assert (force["max_abs_x_error"] < law["max_abs_x_error"]).all()
    # and by the last period the start is forgotten: the drifts agree to rounding
    np.testing.assert_allclose(force["drift_rel_error"], law["drift_rel_error"], rtol=1e-9)


def test_events_are_compared_at_equal_cost(searched):
    at_cost = events_at_cost(searched["reach"], searched["cost"])
    reach = searched["reach"].set_index(["label", "target"])
    for row in at_cost.itertuples():
        assert row.with_events == reach.loc[("RK45, events", row.target), "cost"]
        assert row.without_events == reach.loc[("RK45, no events", row.target), "cost"]


def test_below_the_first_rung_the_search_halves_until_a_run_misses(searched):
    cost = searched["cost"]
    conventional = cost[cost["label"] == "conventional Newmark"].iloc[0]
    target = 2 * conventional["max_abs_x_error"]  # the first rung (10) reaches it
    search = newmark_search(SEARCHED, P, cost, targets=(target,))
    mine = search[search["method"] == "conventional"]
    found = int(mine.loc[mine["reaches"], "steps_per_period"].min())
    assert found < 10 and not mine[mine["steps_per_period"] == found - 1]["reaches"].any()
    assert (found - 1) in set(mine["steps_per_period"]) or found == 1


@pytest.fixture(scope="module")
def adams():
    return cvode_solve(P, T_END, "Adams", 1e-9, 1e-12)


def test_cvode_with_a_root_function_agrees_with_the_exact_solution(adams, exact):
    switches = exact.switch_times[exact.switch_times <= T_END]
    assert len(adams.switches) == len(switches)
    np.testing.assert_allclose(adams.switches, switches, rtol=0, atol=1e-7)
    # each restart holds the coefficient of law (4) for the phase it starts
    np.testing.assert_array_equal(
        adams.segment_coefficients, exact.coefs[: len(adams.switches) + 1]
    )
    assert np.max(np.abs(adams.x - exact(adams.t)[0])) < 1e-6
    assert adams.drift == pytest.approx(
        float(np.diff(exact(np.array([T_END - P.period, T_END]))[0])[0]), rel=1e-7
    )


def test_cvodes_interpolant_replays_the_runs_own_steps(adams):
    # a replayed segment that took other steps would miss the run's points
    np.testing.assert_allclose(adams.x_at(adams.t), adams.x, rtol=0, atol=1e-12)
    between = (adams.t[1:] + adams.t[:-1]) / 2
    assert np.all(np.isfinite(adams.x_at(between)))


def test_cvode_counts_its_finite_difference_jacobians_apart(adams):
    # scikit-sundae's nfev leaves out the two calls of each Jacobian column pair
    assert adams.rhs_calls == adams.nfev + adams.njev * DIMENSION
    assert adams.n_event_calls > len(adams.switches)


def test_cvode_series_are_part_of_the_study_in_their_own_jobs():
    study = WorkPrecisionStudy(
        periods=2,
        steps_per_period=[20],
        rtol=[1e-4],
        solvers=["RK45"],
        cvode=["BDF"],
        batch_cases=0,
    )
    assert study.parts == ["newmark", "RK45", "CVODE-BDF"]
    part = workprecision_part(study, P, "CVODE-BDF")["cost"]
    assert part["label"].tolist() == ["CVODE BDF, events"]
    assert part["integrator"].tolist() == ["cvode"] and part["setting"].tolist() == ["rtol"]
    assert (part[["rhs_calls", "n_event_calls", "n_segments"]] > 0).all().all()


def _reach(rows):
    columns = ["target", "label", "integrator", "reached", "steps_per_period", "rtol"]
    columns += ["max_abs_x_error", "cost"]
    return pd.DataFrame(rows, columns=columns)


def test_advice_takes_each_series_cheapest_setting_in_calls_and_in_time():
    from piperobot.studies.workprecision import advice, advice_verdicts

    nan = math.nan
    calls = _reach(
        [
            (1e-3, "improved Newmark", "newmark", True, 96, nan, 9e-4, 1930),
            (1e-3, "RK45 events", "solve_ivp", True, nan, 1e-4, 8e-4, 4100),
            (1e-6, "improved Newmark", "newmark", False, nan, nan, nan, nan),
            (1e-6, "RK45 events", "solve_ivp", True, nan, 1e-8, 5e-7, 90000),
            (1e-8, "RK45 events", "solve_ivp", False, nan, nan, nan, nan),
        ]
    )
    time = _reach(
        [
            (1e-3, "improved Newmark", "newmark", True, 160, nan, 3e-4, 0.0036),
            (1e-3, "RK45 events", "solve_ivp", True, nan, 1e-4, 8e-4, 0.0126),
            (1e-3, "improved Newmark, batch", "newmark-batch", True, 160, nan, 3e-4, 0.0002),
            (1e-6, "improved Newmark", "newmark", False, nan, nan, nan, nan),
            (1e-6, "RK45 events", "solve_ivp", True, nan, 1e-8, 5e-7, 0.2),
            (1e-6, "improved Newmark, batch", "newmark-batch", False, nan, nan, nan, nan),
        ]
    )
    table = advice(calls, time)
    # the targets of advise only (1e-8 is the study's, not advise's), a row per timed series
    assert table["target"].tolist() == [1e-3] * 3 + [1e-6] * 3
    first = table.iloc[0]
    assert (first["calls_setting"], first["rhs_calls"]) == ("N = 96", 1930)
    assert (first["time_setting"], first["cpu_seconds_per_case"]) == ("N = 160", 0.0036)
    assert table.iloc[1]["calls_setting"] == "rtol = 1e-04"
    # the batch series has no calls of its own, and an unreached target no setting
    assert table.iloc[2]["calls_setting"] == "" and math.isnan(table.iloc[2]["rhs_calls"])
    assert table.iloc[3]["time_setting"] == "" and math.isnan(table.iloc[3]["rhs_calls"])
    said = advice_verdicts(table)
    assert said[0] == (
        "To 1e-03: fewest calls improved Newmark (N = 96, 1,930); least CPU time "
        "improved Newmark, batch (N = 160, 0.2 ms); the improved Newmark 1,930 calls, 3.6 ms."
    )
    assert said[1].startswith("To 1e-06: fewest calls RK45 events (rtol = 1e-08, 90,000)")
    assert said[1].endswith("the improved Newmark does not reach it.")
