"""The validated models of the model, a case and the whole config (config)."""

import math

import pytest
from messages import validation_message
from pydantic import ValidationError

from piperobot.config import (
    Case,
    ConfigError,
    DesignStudy,
    ModelParams,
    PipelineConfig,
    Sweep,
    load_pipeline_config,
)


def test_paper_defaults():
    case = Case(steps_per_period=40)
    assert case.model == ModelParams(omega=1.0, f=1.0, h1=1.0, h2=0.1, x0=0.0, v0=0.0)
    assert case.time_step == 2 * math.pi / 40
    assert case.t_end == 10 * 2 * math.pi
    assert case.method == "improved"


@pytest.mark.parametrize("field", ["omega", "f", "h1", "h2", "x0", "v0"])
@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf])
def test_non_finite_model_values_are_rejected(field, bad):
    message = validation_message(Case, {"steps_per_period": 40, "model": {field: bad}})
    assert message.startswith(f"model.{field}: ")
    assert "finite" in message


@pytest.mark.parametrize("values", [{}, {"steps_per_period": 40, "T": 0.1}])
def test_exactly_one_time_step(values):
    assert "exactly one of steps_per_period" in validation_message(Case, values)


def test_time_step_given_directly():
    assert Case(T=0.25).time_step == 0.25
    assert "T: " in validation_message(Case, {"T": 0.0})


@pytest.mark.parametrize(
    "values, path",
    [
        ({"h_ratio": [1.0]}, "h_ratio.0"),
        ({"h_ratio": [-0.1]}, "h_ratio.0"),
        ({"omega": {"start": 2.0, "stop": 1.0}}, "omega"),
        ({"omega": {"num": 0}}, "omega.num"),
        ({"periods": 0}, "periods"),
        ({"periods": 100000, "steps_per_period": [80]}, ""),
        ({"chunk_size": 0}, "chunk_size"),
        ({"h_ratio": []}, ""),
        ({"steps_per_period": [True]}, "steps_per_period.0"),
        ({"omega": {"spacing": "geometric"}}, "omega.spacing"),
        ({"forcing": ["constant", "constant"]}, "forcing"),
        # a value twice would repeat the map's rows, which its summary cannot reshape
        ({"h_ratio": [0.1, 0.1]}, "h_ratio"),
        ({"steps_per_period": [40, 80, 40]}, "steps_per_period"),
        ({"method": ["conventional", "improved", "improved"]}, "method"),
        ({"omega": {"start": 1.0, "stop": 1.0, "num": 5}}, "omega"),
        ({"forcing": []}, ""),
        ({"forcing": ["rotor"]}, "forcing.0"),
    ],
)
def test_bad_design_sections_are_refused_with_their_path(values, path):
    with pytest.raises(ValidationError) as info:
        DesignStudy.model_validate(values)
    locations = [".".join(map(str, e["loc"])) for e in info.value.errors()]
    assert any(loc.startswith(path) for loc in locations), locations


def test_the_default_config_holds_the_specs_design_study():
    study = PipelineConfig().studies.design
    omega = study.omega
    assert (omega.start, omega.stop, omega.num, omega.spacing) == (0.1, 5.0, 400, "log")
    assert study.h_ratio == [0.05, 0.1, 0.2, 0.5]
    assert study.forcing == ["constant", "unbalance"]
    assert (study.steps_per_period, study.periods) == ([40, 80], 100)
    assert study.n_points == 1600 and study.n_chunks == 1
    big = DesignStudy(omega={"num": 25_000}, chunk_size=2_500)
    assert big.n_points == 100_000 and big.n_chunks == 40  # tens of jobs, not 10^5


@pytest.mark.parametrize("bad", [0, -1, 10_001, 2.5, "50"])
def test_a_bad_chunk_size_is_refused_with_its_path(bad):
    with pytest.raises(ValidationError) as error:
        PipelineConfig(cases={"chunk_size": bad})
    assert error.value.errors()[0]["loc"][:2] == ("cases", "chunk_size")


@pytest.mark.parametrize(
    "study, values",
    [
        ("workprecision", {"steps_per_period": [20, 20]}),
        ("workprecision", {"rtol": [1e-3, 1e-3]}),
        ("workprecision", {"solvers": ["RK45", "RK45"]}),
        ("convergence", {"steps_per_period": [160, 320, 320]}),
        ("convergence", {"method": ["improved", "improved"]}),
    ],
)
def test_a_study_list_that_names_a_value_twice_is_refused(study, values):
    message = validation_message(PipelineConfig, {"studies": {study: values}})
    (field,) = values
    assert message.startswith(f"studies.{study}.{field}: ")
    assert "given more than once; give each value once" in message


def test_one_frequency_is_a_map_of_one_point():
    assert DesignStudy(omega={"start": 1.0, "stop": 1.0, "num": 1}).n_points == 4


# --- cases.sweep: a product of cases, named by index -------------------------------------

OMEGA_SCAN = {
    "name": "omega-scan",
    "model": {"h1": 0.2, "h2": 0.05, "f": 2.0, "omega": {"start": 0.5, "stop": 3.0, "num": 26}},
    "steps_per_period": [40, 80],
    "method": ["conventional", "improved"],
}


def _sweep_error(*sweeps, extra=()):
    from piperobot.config import ConfigError, load_pipeline_config

    with pytest.raises(ConfigError) as error:
        load_pipeline_config({"cases": {"sweep": list(sweeps), "extra": list(extra)}})
    return str(error.value)


def test_a_sweep_is_the_product_of_its_axes_slowest_first():
    from piperobot.plan import Plan

    config = PipelineConfig.model_validate({"cases": {"sweep": [OMEGA_SCAN]}})
    cases = config.case_list()
    swept = [i for i in cases if i.startswith("omega-scan-")]
    assert len(swept) == 26 * 2 * 2 and swept[0] == "omega-scan-0000"
    assert swept[-1] == "omega-scan-0103"
    # index 7: omega is the slowest axis (its 2nd value), then the step, then the method
    seventh = cases["omega-scan-0007"]
    assert (seventh.model.omega, seventh.steps_per_period, seventh.method) == (0.6, 80, "improved")
    assert (seventh.model.h1, seventh.model.h2, seventh.model.f) == (0.2, 0.05, 2.0)
    assert seventh.periods == config.simulation.periods  # not swept: inherited
    # no figures: the sweep runs in the chunk jobs, and stays out of the long tables
    plan = Plan(config)
    assert set(swept) <= set(plan.chunked) and not set(swept) & set(plan.tabled)
    assert plan.tabled == plan.grid_cases


def test_a_range_may_be_logarithmic_and_a_single_number_is_one_value():
    sweep = {
        "name": "h",
        "model": {"h2": {"start": 0.01, "stop": 1.0, "num": 3, "spacing": "log"}, "f": 2.0},
        "T": [0.05, 0.1],
        "method": "improved",
        "periods": 4,
    }
    cases = PipelineConfig.model_validate({"cases": {"sweep": [sweep]}}).case_list()
    h = [c for i, c in cases.items() if i.startswith("h-")]
    assert [c.model.h2 for c in h] == pytest.approx([0.01, 0.01, 0.1, 0.1, 1.0, 1.0], rel=1e-12)
    assert [c.T for c in h] == [0.05, 0.1] * 3 and {c.periods for c in h} == {4.0}


def test_an_id_given_twice_names_both_sources():
    said = _sweep_error(extra=[{"steps_per_period": 40, "method": "improved"}])
    assert said == (
        "cases: case id n40-improved is both cases.grid (steps_per_period 40, method "
        "improved) and cases.extra[0]; give cases.extra[0] a name:"
    )
    said = _sweep_error(OMEGA_SCAN, OMEGA_SCAN)
    assert "case id omega-scan-0000 is both cases.sweep[0] (omega-scan) and cases.sweep[1]" in said


def test_a_sweep_too_large_is_refused_by_its_product_before_it_is_expanded():
    big = OMEGA_SCAN | {"model": {"omega": {"start": 0.5, "stop": 3.0, "num": 5000}}}
    assert "5000 x 2 x 2 = 20,000 cases exceed the limit of 10,000" in _sweep_error(big)


def test_a_bad_value_of_a_sweep_names_its_case():
    bad = OMEGA_SCAN | {"model": {"omega": [1.0, 2.0], "h1": -1.0}}
    said = _sweep_error(bad)
    assert "cases.sweep[0] (omega-scan-0000)" in said and "h1" in said


@pytest.mark.parametrize(
    "folder, why",
    [
        (".", "plain folder names"),
        ("..", "plain folder names"),
        ("a/../b", "plain folder names"),
        ("/tmp/results", "plain folder names"),
        ("my results", "plain folder names"),
        ("src", "source folder src/"),
        ("paper/out", "source folder paper/"),
        ("tests", "source folder tests/"),
    ],
)
def test_an_output_folder_beside_the_sources_is_refused_in_one_line(folder, why):
    with pytest.raises(ConfigError) as error:
        load_pipeline_config({"output_dir": folder})
    (line,) = str(error.value).splitlines()
    assert line.startswith("output_dir: ") and why in line


def test_an_output_folder_is_a_plain_relative_path():
    assert PipelineConfig().output_dir == "results"
    assert load_pipeline_config({"output_dir": "runs/omega-scan/"}).output_dir == "runs/omega-scan"


def test_a_sweep_is_drawn_against_each_axis_whose_other_axes_fit_in_the_panels():
    sweep = Sweep.model_validate(
        {
            "name": "s",
            "model": {
                "omega": {"start": 0.5, "stop": 3.0, "num": 26, "spacing": "log"},
                "f": [1.0, 2.0],
            },
            "steps_per_period": [40, 80],
        }
    )
    # against f, omega's 26 values would make 26 panels: no such figure
    assert sweep.figure_axes() == [("model.omega", ["model.f"])]
    assert sweep.log_axis("model.omega") and not sweep.log_axis("model.f")
    assert sweep.log_axis("steps_per_period")
    only_method = Sweep.model_validate({"name": "m", "steps_per_period": 40})
    assert only_method.figure_axes() == []


def test_a_sweep_that_no_figure_can_draw_is_refused_naming_the_axes_to_fix():
    wide = OMEGA_SCAN | {
        "model": {
            "omega": [1.0, 2.0, 3.0, 4.0],
            "f": [1.0, 2.0, 3.0, 4.0, 5.0],
            "h1": [0.1, 0.2, 0.3, 0.4],
        }
    }
    said = _sweep_error(wide)
    assert "more than 12 panels" in said and "fix one of" in said
    assert len(said.splitlines()) == 1
