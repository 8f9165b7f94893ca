"""The LaTeX of the studies (latex.studies): tables, numbers, figure floats."""

import math
import re
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from piperobot.config import (
    ConvergenceStudy,
    DesignStudy,
    ModelParams,
    SensitivityStudy,
    WorkPrecisionStudy,
)
from piperobot.latex.studies import (
    design_macros,
    orders_table_tex,
    reach_table_tex,
    sensitivity_macros,
    study_figures_tex,
    workprecision_macros,
    workprecision_tex,
)
from piperobot.outputs import figure_numbers, study_figure_names
from piperobot.studies.convergence import convergence_errors, observed_orders
from piperobot.studies.design import WEAK_COLUMNS, design_findings
from piperobot.studies.sensitivity import RATIO_METRICS, sensitivity_summary
from piperobot.studies.workprecision import newmark_targets, target_winners


@pytest.fixture(scope="module")
def convergence():
    study = ConvergenceStudy()
    errors = convergence_errors(study, ModelParams())
    return errors, observed_orders(errors, study.fit_from)


def test_orders_table_says_about_two_for_improved_displacement(convergence):
    _, orders = convergence
    text = orders_table_tex(orders)
    row = next(line for line in text.splitlines() if line.startswith("largest displacement"))
    cells = row.removesuffix(r" \\").split("&")[1:]
    conventional, improved = (float(cell.split()[0]) for cell in cells)
    # each order carries the half-width of its interval, the improved one's small
    assert r"$\pm$" in cells[0] and float(cells[1].split()[-1]) < 0.1
    assert abs(improved - 2.0) < 0.1
    assert 1.8 < conventional < 2.4  # about 2 by least squares, with irregular ratios


def _ratios() -> pd.DataFrame:
    """Steps 38..82 (integers) and three non-integers, with ratios that grow with N."""
    steps = [float(n) for n in range(38, 83)] + [39.5, 60.5, 81.5]
    frame = pd.DataFrame(
        {
            "T": [2 * math.pi / n for n in steps],
            "steps_per_period": steps,
            "commensurate": [float(n).is_integer() for n in steps],
        }
    )
    for k, metric in enumerate(RATIO_METRICS):
        frame[f"{metric}_ratio"] = frame["steps_per_period"] * (k + 1)
    frame["offset_backward"] = 0.75
    frame["offset_forward"] = 0.5
    # the conventional residual's largest is at the first switches below N = 60
    frame["conventional_force_error_origin"] = 1.0
    frame["conventional_force_error_later"] = np.where(frame["steps_per_period"] < 60, 0.5, 1.0)
    return frame.sort_values("steps_per_period").reset_index(drop=True)


def test_sensitivity_macros_quote_the_summary_and_place_the_papers_steps():
    ratios = _ratios()
    study = SensitivityStudy(steps_per_period={"start": 38, "stop": 82})
    values = sensitivity_macros(ratios, sensitivity_summary(ratios), study)
    assert values["sens", "count_commensurate"] == "45"
    assert values["sens", "count_incommensurate"] == "3"
    # force_error_origin ratio = N: the median of 38..82 is 60
    assert values["sens", "origin_comm_median"] == "60.0"
    assert values["sens", "origin_comm_at_max"] == "82"
    assert values["sens", "origin_incomm_at_min"] == "39.5"
    # N = 40 has two integer steps below it of 45
    assert values["sens", "origin_n40_rank"] == f"{100 * 2 / 45:.0f}"
    assert values["sens", "later_n80"] == "160"
    # held for (1 - offset) T
    assert values["sens", "held_backward_n40"] == f"{0.25 * 2 * math.pi / 40:#.3g}"
    assert values["sens", "held_forward_n80"] == f"{0.5 * 2 * math.pi / 80:#.3g}"
    # the largest share of a step held, of both phases at both steps: 1 - 0.5
    assert values["sens", "heldshare_max"] == "50"
    # integers 38..59 (22) at the first switches, 60..82 (23) at a settled one
    assert (values["sens", "origin_first_count"], values["sens", "origin_settled_count"]) == (
        "22",
        "23",
    )
    assert (values["sens", "origin_first_n40"], values["sens", "origin_first_n80"]) == ("1", "0")
    # the origin ratio is N itself: slope 1, median of ratio / N 1
    assert values["sens", "origin_comm_slope"] == r"\ensuremath{1.00}"
    assert values["sens", "origin_comm_per_n"] == "1.00"


def _cost() -> pd.DataFrame:
    rows = []
    for method, errors in (("conventional", [1e-2, 2e-3]), ("improved", [5e-3, 1e-3])):
        for n, error in zip((20, 40), errors, strict=True):
            rows.append(
                {
                    "label": f"{method} Newmark",
                    "method": method,
                    "integrator": "newmark",
                    "events": False,
                    "steps_per_period": float(n),
                    "rtol": math.nan,
                    "max_abs_x_error": error,
                    "max_abs_x_error_points": error / 2,
                    "n_points": 10 * n + 1,
                    "rhs_calls": 10 * n,
                    "n_event_calls": 0,
                }
            )
    for events, errors, calls in (
        (True, [4e-3, 1e-5], [150, 300]),
        (False, [8e-3, 1e-4], [100, 500]),
    ):
        for rtol, error, count in zip((1e-3, 1e-5), errors, calls, strict=True):
            rows.append(
                {
                    "label": f"RK45, {'events' if events else 'no events'}",
                    "method": "RK45",
                    "integrator": "solve_ivp",
                    "events": events,
                    "steps_per_period": math.nan,
                    "rtol": rtol,
                    "max_abs_x_error": error,
                    "max_abs_x_error_points": error / 4,
                    "n_points": count // 10,
                    "rhs_calls": count,
                    "n_event_calls": count // 4 if events else 0,
                }
            )
    return pd.DataFrame(rows)


def _reach(cost: pd.DataFrame, targets=(1e-2, 1e-3)) -> pd.DataFrame:
    rows = []
    for target in targets:
        for label, series in cost.groupby("label", sort=False):
            good = series[series["max_abs_x_error"] <= target]
            best = good.loc[good["rhs_calls"].idxmin()] if len(good) else None
            rows.append(
                {
                    "target": target,
                    "label": label,
                    "integrator": series["integrator"].iloc[0],
                    "reached": best is not None,
                    "cost": math.nan if best is None else float(best["rhs_calls"]),
                }
            )
    return pd.DataFrame(rows)


STUDY = WorkPrecisionStudy(steps_per_period=[20, 40], rtol=[1e-3, 1e-5], solvers=["RK45"])


def test_workprecision_macros_say_who_wins_as_the_rows_show():
    cost = _cost()
    values = workprecision_macros(cost, _reach(cost), STUDY)
    # at 1e-2: RK45 without events, 100 calls, against the improved Newmark's 200
    assert values["wp", "best_t2"] == r"\texttt{RK45} without events"
    assert values["wp", "factor_t2"] == "2.00"
    # at 1e-3: RK45 with events (300 calls) against the improved Newmark's 400
    assert values["wp", "best_t3_calls"] == "300 calls"
    assert values["wp", "improved_t3_calls"] == "400 calls"
    # the verdict of the text: 0, an event-located solver is cheapest at every target
    assert values["wp", "verdict"] == "0" and values["wp", "newmark_targets"] == ""
    # per target reached: the best is RK45 and the improved Newmark costs twice as much (2)
    assert values["wp", "who_wins_count"] == "2"
    assert values["wp", "who_wins"].startswith(
        r"\wpwin{$\le \ensuremath{10^{-2}}$}{\texttt{RK45} without events}{100 calls}"
        "{2}{200 calls}{}{2.00}; "
    )
    assert values["wp", "x_ratios"] == "2.00, 2.00"
    assert values["wp", "rtol_tightest"] == r"\ensuremath{10^{-5}}"
    # at equal cost: 1e-2 takes 150 calls with events, 100 without; 1e-3 takes 300
    # with events and 500 without
    assert values["wp", "events_cheaper"] == r"\wpnothing"
    assert values["wp", "events_dearer"] == r"\texttt{RK45} (at $\ensuremath{10^{-2}}$)"
    # RK45 without events reaches 1e-2 for 100 calls, not 1e-3 below the improved's 400
    assert values["wp", "beat_improved_count"] == "1"
    assert values["wp", "beat_improved"] == r"\texttt{RK45} with events"
    assert values["wp", "adaptive_count"] == "2"  # RK45 with events and without
    # the common grid's errors are 2 and 4 times those at the points
    assert values["wp", "own_points_factor_max"] == "4.00"
    assert (values["wp", "points_min"], values["wp", "points_max"]) == ("10", "401")
    assert values["wp", "event_share_min"] == "25"
    # a target no series reaches still has its macros
    assert values["wp", "best_t8"] == r"\wpnoseries"
    assert values["wp", "improved_t8_calls"] == r"\wpnotreached"
    assert "time_who_wins" not in {name for _, name in values}


def test_the_study_picks_the_cheapest_series_and_the_improved_newmarks_cost_per_target():
    winners = target_winners(_reach(_cost(), targets=(1e-2, 1e-3, 1e-6))).set_index("target")
    assert winners.loc[1e-2, ["best_label", "best_cost", "improved_cost"]].tolist() == [
        "RK45, no events",
        100.0,
        200.0,
    ]
    assert winners.loc[1e-3, ["best_label", "ivp_label", "ivp_cost"]].tolist() == [
        "RK45, events",
        "RK45, events",
        300.0,
    ]
    # nothing reaches 1e-6: no label, no cost
    assert winners.loc[1e-6, ["best_label", "ivp_label"]].isna().all()
    assert math.isnan(winners.loc[1e-6, "improved_cost"])
    assert newmark_targets(_reach(_cost())) == []


def test_the_verdict_names_the_newmark_targets_when_newmark_is_cheapest():
    cost = _cost()
    cost.loc[cost["label"] == "improved Newmark", "rhs_calls"] = [10, 20]
    values = workprecision_macros(cost, _reach(cost), STUDY)
    assert values["wp", "verdict"] == "1"
    assert values["wp", "newmark_targets"] == (
        r"$\ensuremath{10^{-3}}$ and $\ensuremath{10^{-2}}$"  # ascending
    )
    # the improved Newmark is the best: set beside the cheapest solve_ivp solver (0)
    assert r"{20 calls}{0}{300 calls}{\texttt{RK45} with events}{15.0}" in values["wp", "who_wins"]


def test_the_start_up_pair_gives_the_signed_change_per_step_count():
    startup = pd.DataFrame(
        [
            [40, "law", 0.2, -0.5],
            [40, "force", 0.15, -0.5],
            [80, "law", 0.1, -0.25],
            [80, "force", 0.11, -0.25 + 3e-15],
        ],
        columns=["steps_per_period", "start", "max_abs_x_error", "drift_rel_error"],
    )
    cost = _cost()
    values = workprecision_macros(cost, _reach(cost), STUDY, startup=startup)
    # (0.15 - 0.2) / 0.2 = -25 %, (0.11 - 0.1) / 0.1 = +10 %: signed, per N
    assert values["wp", "startup_n40"] == r"\ensuremath{-25.0}"
    assert values["wp", "startup_n80"] == "10.0"
    assert values["wp", "startup_drift"] == r"\ensuremath{3.00\times10^{-15}}"


def test_timed_macros_name_the_cpu_and_switch_the_text():
    cost = _cost()
    timings = cost.assign(cpu="Some CPU 3000", repeats=3)
    values = workprecision_macros(cost, _reach(cost), STUDY, timings, _reach(cost))
    assert values["wp", "cpu"] == "Some CPU 3000" and values["wp", "repeats"] == "3"
    assert r"\wptimedtrue" in workprecision_tex(values, timed=True)
    untimed = workprecision_tex(values, timed=False)
    assert r"\newif\ifwptimed" in untimed and r"\wptimedtrue" not in untimed


def test_reach_table_bolds_the_fewest_calls_and_dashes_what_is_not_reached():
    cost = _cost()
    text = reach_table_tex(_reach(cost, targets=(1e-2, 1e-3, 1e-6)))
    rows = {line.split(" & ")[0]: line for line in text.splitlines() if " & " in line}
    assert rows[r"\texttt{RK45} without events"].split(" & ")[1] == r"\textbf{100}"
    assert rows[r"\texttt{RK45} with events"].split(" & ")[2] == r"\textbf{300}"
    assert rows["conventional Newmark"].split(" & ")[2] == "---"
    assert rows["improved Newmark"].removesuffix(r" \\").split(" & ")[3] == "---"


def _summary(signs: pd.DataFrame, trends: list[str]) -> dict[str, pd.DataFrame]:
    largest = pd.DataFrame(
        [
            {
                "forcing": forcing,
                "method": method,
                "steps_per_period": 40,
                "h_ratio": 0.1,
                "omega": 2.0,
                "drift_rel_error": -0.02 if method == "conventional" else 0.004,
                "omega_grid": 2.1,
                "drift_rel_error_grid": -0.019 if method == "conventional" else 0.0039,
            }
            for forcing in ("constant", "unbalance")
            for method in ("conventional", "improved")
        ]
    )
    half = largest.assign(drift_rel_error=largest["drift_rel_error"] * 1.001)
    trend = pd.DataFrame(
        [
            {"forcing": f, "h_ratio": 0.1, "trend": t, "omega_best": 1.5}
            for f, t in zip(("constant", "unbalance"), trends, strict=True)
        ]
    )
    offsets = pd.DataFrame(
        {
            "omega": [1.0, 2.0, 3.0],
            "h_ratio": 0.1,
            "steps_per_period": 40,
            "offset_backward": [0.8, 0.1, 0.5],
            "offset_forward": [0.2, 0.4, 0.6],
        }
    )
    return {
        "largest": largest,
        "largest_half": half,
        "offsets": offsets,
        "trends": trend,
        "signs": signs,
    }


SIGN_COLUMNS = ["forcing", "method", "steps_per_period", "h_ratio", "omega"]


def test_design_macros_quote_the_refined_maxima_and_the_signs():
    signs = pd.DataFrame([["constant", "improved", 40, 0.1, 3.5]], columns=SIGN_COLUMNS)
    study = DesignStudy(steps_per_period=[40])
    values = design_macros(_summary(signs, ["falls", "rises"]), np.array([0.9, 1.0]), study)
    assert values["design", "conventional_n40"] == r"\ensuremath{-2.00}"
    assert values["design", "conventional_n40_grid"] == r"\ensuremath{-1.90}"
    assert values["design", "half_shift"] == "0.100"
    assert values["design", "unbalance_same"] == "1"
    # each method's sign for the text's \designsign: 0 negative everywhere, 2 changes sign
    assert values["design", "sign_text"] == (
        r"\designsign{conventional}{0}{}; "
        r"\designsign{improved}{2}{$\omega = 3.50$ ($N = 40$, $h_2/h_1 = 0.1$)}"
    )
    assert values["design", "best_frequency"] == "0"
    # falls (0) under constant forcing, rises (1) under the unbalance
    assert values["design", "constant_trend"] == "0"
    assert values["design", "unbalance_trend"] == "1"
    # one wrap of the backward offset (0.8 to 0.1), none of the forward one
    assert values["design", "wraps_backward_n40"] == "1"
    assert values["design", "wraps_forward_n40"] == "0"
    assert values["design", "spacing"] == "0"  # logarithmically
    # no largest error lies on the map's edge (omega 0.1 or 5)
    assert values["design", "edge_count"] == "0"
    # a stretch of 3 of the map's 400 x 1 constant-forcing points where the factor is 1.2
    weak = pd.DataFrame(
        [
            ["constant", 40, 0.1, 1.0, 1.1, 3, 1.2, 1.05],
            ["unbalance", 40, 0.1, 1.0, 1.1, 3, 1.2, 1.05],
        ],
        columns=WEAK_COLUMNS,
    )
    summary = _summary(signs, ["falls", "rises"]) | {"weak": weak}
    values = design_macros(summary, np.array([1.0]), study)
    assert values["design", "weak_count"] == "1" and values["design", "weak_smallest"] == "1.20"
    assert values["design", "weak_share"] == f"{100 * 3 / (400 * 4):.3g}"


def test_a_largest_error_on_the_maps_edge_is_named_with_its_2_h1_t():
    signs = pd.DataFrame([["constant", "improved", 40, 0.1, 3.5]], columns=SIGN_COLUMNS)
    summary = _summary(signs, ["falls", "rises"])
    summary["largest"].loc[summary["largest"]["method"] == "improved", "omega"] = 0.1
    values = design_macros(summary, np.array([1.0]), DesignStudy(steps_per_period=[40]), h1=1.0)
    assert values["design", "edge_count"] == "1" and values["design", "edge_oscillates"] == "1"
    # T = 2 pi / (40 * 0.1) = 1.57: 2 h1 T = 3.14, above 2
    assert values["design", "edge"] == (
        r"improved, $N = 40$, $\omega = 0.100$, where $2h_1T = 3.14$"
    )


def test_the_design_study_decides_signs_trends_and_wraps():
    signs = pd.DataFrame([["constant", "improved", 40, 0.1, 3.5]], columns=SIGN_COLUMNS)
    found = design_findings(_summary(signs, ["falls", "peaks"]), DesignStudy())
    assert found.everywhere == {"conventional": -1, "improved": 0}
    assert found.sign_changes["improved"]["omega"].tolist() == [3.5]
    assert found.monotonic == {"constant": "falls", "unbalance": None}
    assert found.interior["forcing"].tolist() == ["unbalance"]
    assert found.wraps == {(40, "backward"): 1, (40, "forward"): 0}
    assert found.unbalance_same is True
    assert found.half_shift == pytest.approx(1e-3)
    assert set(found.shown["forcing"]) == {"constant"}


def test_design_macros_report_an_interior_maximum_as_a_best_frequency():
    signs = pd.DataFrame(columns=SIGN_COLUMNS)
    study = DesignStudy(steps_per_period=[40])
    values = design_macros(_summary(signs, ["peaks", "rises"]), np.array([1.0]), study)
    assert values["design", "best_frequency"] == "1"
    assert values["design", "best_frequency_places"] == (
        r"$\omega = 1.50$ (constant, $h_2/h_1 = 0.1$)"
    )
    assert values["design", "constant_trend"] == "2"  # no one trend: the list says
    assert values["design", "constant_trend_list"] == r"\designtrendat{2}{0.100}{1.50}"
    assert r"\designsign{improved}{1}{}" in values["design", "sign_text"]


def test_the_timed_figure_is_placed_only_when_the_study_is_timed():
    def written(timed):
        numbers = figure_numbers([], study_figure_names([40], True, timed))
        return study_figures_tex([40], True, timed, numbers)

    untimed, timed = written(False), written(True)
    assert r"\@namedef{studyfig@workprecision-time}{%" in untimed
    assert "workprecision-time.pdf" not in untimed
    assert "figures/studies/workprecision-time.pdf" in timed
    for name in ("sensitivity", "workprecision", "design-sawtooth"):
        assert f"figures/studies/{name}.pdf" in untimed


def test_the_text_defines_every_sentence_the_macros_choose():
    # the macros name sentences of main.tex (\wpwin, \designsign, ...): a name
    # main.tex lacked would stop the LaTeX run
    main = (Path(__file__).resolve().parents[1] / "paper" / "main.tex").read_text()
    defined = set(re.findall(r"\\newcommand\{\\(\w+)\}", main))
    cost = _cost()
    signs = pd.DataFrame([["constant", "improved", 40, 0.1, 3.5]], columns=SIGN_COLUMNS)
    values = workprecision_macros(cost, _reach(cost, targets=(1e-2, 1e-8)), STUDY)
    values |= design_macros(
        _summary(signs, ["peaks", "rises"]), np.array([1.0]), DesignStudy(steps_per_period=[40])
    )
    named = {n for text in values.values() for n in re.findall(r"\\((?:wp|design)\w*)", text)}
    assert {"wpwin", "wpnoseries", "wpnothing", "designsign", "designtrendat"} <= named
    assert named <= defined


@pytest.mark.parametrize(
    ("shape", "trend"),
    [(lambda n: 3.0 * n, "1"), (lambda n: 0 * n + 4.0, "0"), (lambda n: 1e3 / n, "2")],
)
def test_the_text_says_a_factor_grows_only_where_its_interval_says_so(shape, trend):
    ratios = _ratios()
    for metric in RATIO_METRICS:
        ratios[f"{metric}_ratio"] = shape(ratios["steps_per_period"])
    values = sensitivity_macros(ratios, sensitivity_summary(ratios), SensitivityStudy())
    assert {values["sens", f"{n}_comm_trend"] for n in ("origin", "x", "drift")} == {trend}
    main = (Path(__file__).resolve().parents[1] / "paper" / "main.tex").read_text()
    # every growth claim of the text goes through the macro that reads the code
    assert "grows with $N$" not in main.replace(r"\or grows with $N$\or", "")
