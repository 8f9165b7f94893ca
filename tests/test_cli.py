"""The piperobot command line (cli)."""

import argparse
import json
import os
import subprocess
import sys
from pathlib import Path
from typing import get_args

import pandas as pd
import pytest
from clirun import run_cli

from piperobot.cli import REPEAT_ADDS, REPEAT_REFUSED, build_parser, main
from piperobot.config import (
    Case,
    DesignStudy,
    ExactRun,
    Forcing,
    Method,
    ModelParams,
    OmegaRange,
)
from piperobot.io import read_samples, read_table
from piperobot.numerics.exact import solve_exact
from piperobot.studies.design import design_points, design_table


def test_simulate_then_metrics(tmp_path, capsys):
    out = tmp_path / "n40.parquet"
    assert (
        main(["simulate", "--steps-per-period", "40", "--method", "improved", "--out", str(out)])
        == 0
    )
    samples, case = read_samples(out)
    assert case == Case(steps_per_period=40, method="improved")
    assert main(["metrics", str(out)]) == 0
    metrics = json.loads(capsys.readouterr().out)
    assert metrics["n_crossings"] == len(solve_exact(case.model, case.t_end).switch_times)
    assert metrics["n_steps"] == len(samples) - 1


def test_model_options_reach_the_case(tmp_path):
    out = tmp_path / "c.parquet"
    args = (
        "simulate --time-step 0.1 --method conventional --periods 2 --omega 2 --f -1"
        " --h1 0.5 --h2 0.2 --x0 1 --v0 -0.5"
    )
    assert main([*args.split(), "--out", str(out)]) == 0
    _, case = read_samples(out)
    assert case.model.model_dump() == dict(omega=2, f=-1, h1=0.5, h2=0.2, x0=1, v0=-0.5)
    assert (case.T, case.periods) == (0.1, 2)


def test_exact_command(tmp_path, capsys):
    out = tmp_path / "exact.parquet"
    assert main(["exact", "--periods", "3", "--points-per-period", "50", "--out", str(out)]) == 0
    samples, run = read_samples(out)
    assert samples.crossing.sum() == len(solve_exact(run.model, run.t_end).switch_times)
    assert main(["metrics", str(out)]) == 0
    assert json.loads(capsys.readouterr().out)["max_abs_x_error"] == 0.0


SIMULATE = ["simulate", "--steps-per-period", "40", "--method", "improved"]


@pytest.mark.parametrize(
    "args, option",
    [
        (["simulate", "--steps-per-period", "0", "--method", "improved"], "--steps-per-period"),
        (["simulate", "--steps-per-period", "x", "--method", "improved"], "--steps-per-period"),
        (["simulate", "--time-step", "-0.1", "--method", "improved"], "--time-step"),
        (["simulate", "--method", "improved"], "--steps-per-period"),
        (
            ["simulate", "--steps-per-period", "4", "--time-step", "1", "--method", "improved"],
            "--time-step",
        ),
        (["simulate", "--steps-per-period", "40", "--method", "smart"], "--method"),
        ([*SIMULATE, "--integrator", "euler"], "--integrator"),
        ([*SIMULATE, "--omega", "0"], "--omega"),
        ([*SIMULATE, "--omega", "nan"], "--omega"),
        ([*SIMULATE, "--f", "inf"], "--f"),
        ([*SIMULATE, "--h1", "-1"], "--h1"),
        ([*SIMULATE, "--h2", "nan"], "--h2"),
        ([*SIMULATE, "--x0=-inf"], "--x0"),
        ([*SIMULATE, "--v0", "nan"], "--v0"),
        ([*SIMULATE, "--periods", "0"], "--periods"),
        (["exact", "--points-per-period", "1"], "--points-per-period"),
        (["exact", "--periods", "-2"], "--periods"),
    ],
)
def test_bad_input_exits_2_with_one_line_and_no_file(tmp_path, capsys, args, option):
    out = tmp_path / "out.parquet"
    assert main([*args, "--out", str(out)]) == 2
    captured = capsys.readouterr()
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1, captured.err
    assert option in lines[0]
    assert "Traceback" not in captured.err
    assert captured.out == ""
    assert not out.exists()
    assert list(tmp_path.iterdir()) == []


def test_metrics_of_missing_file(tmp_path, capsys):
    assert main(["metrics", str(tmp_path / "nope.parquet")]) == 2
    assert "no such file" in capsys.readouterr().err


def test_console_script_reports_without_traceback(tmp_path):
    result = subprocess.run(
        [
            sys.executable,
            "-m",
            "piperobot.cli",
            *SIMULATE,
            "--h1",
            "-3",
            "--out",
            str(tmp_path / "x.parquet"),
        ],
        capture_output=True,
        text=True,
    )
    assert result.returncode == 2
    assert result.stderr == (
        "piperobot simulate: error: --h1: must be greater than or equal to 0 (got -3.0)\n"
    )


#: Run as a child: a command, then the libraries it loaded, one a line.
LOADED = (
    "import sys; from piperobot.cli import main; status = main(sys.argv[1:]); "
    "print(*sorted(name for name in sys.modules if '.' not in name), sep='\\n'); "
    "sys.exit(status)"
)


@pytest.mark.parametrize(
    "command",
    [
        [*SIMULATE, "--out", "s.parquet"],
        ["exact", "--periods", "1", "--points-per-period", "10", "--out", "e.parquet"],
    ],
    ids=["simulate", "exact"],
)
def test_the_commands_that_write_samples_start_without_pandas(tmp_path, command):
    # pandas is a third of such a command's start; a module-level import of it
    # anywhere on the way (pyarrow's pa.array asks for it too) brings it back
    done = subprocess.run(
        [sys.executable, "-c", LOADED, *command], cwd=tmp_path, capture_output=True, text=True
    )
    assert done.returncode == 0, done.stderr
    loaded = set(done.stdout.split())
    assert {"numpy", "pyarrow", "pydantic"} <= loaded and "pandas" not in loaded
    assert len(read_samples(tmp_path / command[-1])[0]) > 1


def _design_cli(tmp_path, *args):
    out = tmp_path / "design.parquet"
    return out, run_cli("design", *args, "--out", str(out))


def test_design_command_writes_the_pipelines_table(tmp_path):
    out, result = _design_cli(
        tmp_path,
        "--omega-start",
        "0.3",
        "--omega-stop",
        "4",
        "--omega-num",
        "5",
        "--h-ratio",
        "0",
        "0.1",
        "0.5",
        "--periods",
        "12",
    )
    assert result.returncode == 0, result.stderr
    assert result.stderr == ""  # no progress bar on a pipe
    study = DesignStudy(
        omega={"start": 0.3, "stop": 4.0, "num": 5}, h_ratio=[0.0, 0.1, 0.5], periods=12
    )
    expected = design_table(study, ModelParams(), design_points(study))
    pd.testing.assert_frame_equal(read_table(out)[0], expected, check_exact=True)


def test_design_command_refuses_bad_options_in_one_line(tmp_path):
    out, result = _design_cli(tmp_path, "--h-ratio", "1.0")
    assert result.returncode == 2 and "--h-ratio" in result.stderr
    assert len(result.stderr.strip().splitlines()) == 1 and not out.exists()
    _, result = _design_cli(tmp_path, "--periods", "100000", "--steps-per-period", "80")
    assert result.returncode == 2 and "limit of 2,000,000" in result.stderr


def test_design_command_takes_the_spacing_and_the_forcing(tmp_path):
    args = ["--omega-num", "3", "--h-ratio", "0.2", "--periods", "5"]
    out, result = _design_cli(
        tmp_path, *args, "--omega-spacing", "linear", "--forcing", "constant"
    )
    assert result.returncode == 0, result.stderr
    study = DesignStudy(
        omega={"num": 3, "spacing": "linear"}, h_ratio=[0.2], periods=5, forcing=["constant"]
    )
    expected = design_table(study, ModelParams(), design_points(study))
    pd.testing.assert_frame_equal(read_table(out)[0], expected, check_exact=True)
    assert sorted(set(expected["omega"])) == pytest.approx([0.1, 2.55, 5.0])


# --- a repeated option adds its values or is refused, never silently dropped -------------


def _subcommands():
    parser = build_parser()
    (commands,) = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
    return commands.choices


def _value(action, k=0):
    """A value the option takes (its ``k``-th choice, or one of its type)."""
    if action.choices:
        return list(action.choices)[k % len(action.choices)]
    return str(k + 1) if action.type in (int, float) else f"v{k}"


def _required(sub, but):
    """The arguments ``sub`` requires besides the option ``but``."""
    args = []
    for group in sub._mutually_exclusive_groups:
        if group.required and but not in group._group_actions:
            args += [group._group_actions[0].option_strings[0], _value(group._group_actions[0])]
    for action in sub._actions:
        if action.required and action is not but:
            args += [*action.option_strings[:1], _value(action)]
    return args


OPTIONS = [
    pytest.param(name, action.dest, id=f"{name} {action.option_strings[0]}")
    for name, sub in _subcommands().items()
    for action in sub._actions
    if action.option_strings and action.dest != "help"
]


@pytest.mark.parametrize("command, dest", OPTIONS)
def test_a_repeated_option_adds_its_values_or_is_refused_in_one_line(
    tmp_path, monkeypatch, capsys, command, dest
):
    monkeypatch.chdir(tmp_path)  # where --out v0 would go if a repeat were not refused
    sub = _subcommands()[command]
    (action,) = [a for a in sub._actions if a.dest == dest]
    option, first, second = action.option_strings[0], _value(action, 0), _value(action, 1)
    args = [command, *_required(sub, action)]
    if action.nargs in ("+", "*") or isinstance(action, argparse._AppendAction):
        assert REPEAT_ADDS in action.help
        repeated = build_parser().parse_args([*args, option, first, option, second])
        convert = action.type or str
        assert getattr(repeated, dest) == [convert(first), convert(second)]
        if action.nargs in ("+", "*"):
            once = build_parser().parse_args([*args, option, first, second])
            assert getattr(once, dest) == getattr(repeated, dest)
    else:
        assert action.nargs is None, f"{option}: a kind of option this test does not know"
        assert REPEAT_REFUSED in action.help
        assert main([*args, option, first, option, second]) == 2
        captured = capsys.readouterr()
        assert captured.err == f"piperobot {command}: error: {option} given twice; give it once\n"
        assert captured.out == ""


def test_design_keeps_every_value_of_a_repeated_option(tmp_path):
    out = tmp_path / "design.parquet"
    args = "design --omega-num 2 --periods 5 --steps-per-period 20 --forcing constant"
    repeats = "--h-ratio 0 --h-ratio 0.999999999 --method conventional --method improved"
    assert main([*args.split(), *repeats.split(), "--out", str(out)]) == 0
    table = read_table(out)[0]
    assert sorted(set(table["h_ratio"])) == [0.0, 0.999999999]
    assert sorted(set(table["method"])) == ["conventional", "improved"]


@pytest.mark.parametrize(
    "option, value", [("--forcing", "constant"), ("--h-ratio", "0.1"), ("--method", "improved")]
)
def test_a_value_given_twice_is_refused_naming_its_option(tmp_path, capsys, option, value):
    out = tmp_path / "design.parquet"
    assert main(["design", option, value, option, value, "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"piperobot design: error: {option}: {value} given more than once")
    assert len(err.splitlines()) == 1 and not out.exists()


@pytest.mark.parametrize("existing", [False, True])
def test_schema_names_a_read_only_folder_as_the_other_commands_do(
    tmp_path, monkeypatch, capsys, existing
):
    # a file that exists is replaced by a new one beside it: the folder decides too
    folder = tmp_path / "ro"
    folder.mkdir()
    if existing:
        (folder / "s.json").write_text("{}")
    folder.chmod(0o555)
    if os.geteuid() == 0:  # root writes through permissions: access() answers as for a user
        access = os.access
        monkeypatch.setattr(
            os, "access", lambda p, m, **k: Path(p) != folder and access(p, m, **k)
        )
    try:
        assert main(["schema", "--out", str(folder / "s.json")]) == 2
        schema = capsys.readouterr()
        assert main([*SIMULATE, "--out", str(folder / "s.parquet")]) == 2
        simulate = capsys.readouterr()
    finally:
        folder.chmod(0o755)
    line = f"--out: {folder}/s.json: the folder {folder} is not writable\n"
    assert schema.err == f"piperobot schema: error: {line}"
    assert simulate.err == f"piperobot simulate: error: {line}".replace("s.json", "s.parquet")
    assert schema.out == ""
    assert [p.name for p in folder.iterdir()] == (["s.json"] if existing else [])
    assert not existing or (folder / "s.json").read_text() == "{}"


@pytest.mark.parametrize(
    "step, shown",
    [("1e-300", "6.3e+301"), ("1e-20", "6.3e+21"), ("1e-12", "62,831,853,071,796")],
)
def test_a_large_step_count_is_shown_short(tmp_path, capsys, step, shown):
    # up to 10^15 steps in full with separators, above that not in its 300 digits
    out = tmp_path / "x.parquet"
    assert main(["simulate", "--time-step", step, "--method", "improved", "--out", str(out)]) == 2
    assert capsys.readouterr().err == (
        "piperobot simulate: error: --steps-per-period/--time-step/--periods: "
        f"{shown} time steps exceed the limit of 2,000,000 per case; "
        "use a larger time step or fewer periods\n"
    )


# --- the choices and defaults are the models', and --help shows every default ------------


@pytest.mark.parametrize("command, dest", OPTIONS)
def test_every_options_help_shows_its_default_or_that_it_is_required(command, dest):
    sub = _subcommands()[command]
    (action,) = [a for a in sub._actions if a.dest == dest]
    required = action.required or any(
        action in group._group_actions and group.required
        for group in sub._mutually_exclusive_groups
    )
    if required:
        assert action.default is None and "required" in action.help
    else:
        assert "(default " in action.help or action.help.startswith("default ")


def _defaults(command):
    sub = _subcommands()[command]
    return {a.dest: a.default for a in sub._actions if a.option_strings}, {
        a.dest: a.choices for a in sub._actions if a.choices
    }


def test_the_commands_defaults_and_choices_are_the_models():
    model = ModelParams().model_dump()
    simulate, simulate_choices = _defaults("simulate")
    assert simulate["periods"] == Case.model_fields["periods"].default
    assert simulate_choices["method"] == get_args(Method)
    exact, _ = _defaults("exact")
    run = ExactRun()
    assert (exact["periods"], exact["points_per_period"]) == (run.periods, run.points_per_period)
    for defaults in (simulate, exact):
        assert {name: defaults[name] for name in model} == model
    design, choices = _defaults("design")
    study = DesignStudy()
    omega = [design[f"omega_{k}"] for k in ("start", "stop", "num", "spacing")]
    assert omega == [study.omega.start, study.omega.stop, study.omega.num, study.omega.spacing]
    assert [design[k] for k in ("h_ratio", "steps_per_period", "method", "forcing")] == [
        study.h_ratio,
        study.steps_per_period,
        study.method,
        study.forcing,
    ]
    assert design["periods"] == study.periods
    assert choices["omega_spacing"] == get_args(OmegaRange.model_fields["spacing"].annotation)
    assert choices["forcing"] == get_args(Forcing)
    assert {name: design[name] for name in ("f", "h1", "x0", "v0")} == {
        name: model[name] for name in ("f", "h1", "x0", "v0")
    }


def test_check_config_refuses_always_without_latexmk_as_the_pipeline_does(
    tmp_path, monkeypatch, capsys
):
    import piperobot.plan

    monkeypatch.chdir(tmp_path)
    (tmp_path / "always.yaml").write_text("paper: {pdf: always}\n")
    monkeypatch.setattr(piperobot.plan.shutil, "which", {}.get)
    assert main(["check-config", "always.yaml"]) == 2
    err = capsys.readouterr().err
    assert err.startswith(
        "piperobot check-config: error: paper.pdf is 'always' but latexmk is not installed; "
        "install TeX with"
    )
    assert len(err.splitlines()) == 1
    monkeypatch.setattr(piperobot.plan.shutil, "which", {"latexmk": "/bin/latexmk"}.get)
    assert main(["check-config", "always.yaml"]) == 0
    assert capsys.readouterr().out.startswith("always.yaml: valid; 4 cases: n40-conventional")


# --- what a newcomer reads: names, the model's words, the hint of a close option ---------


def test_the_top_help_has_no_markup_and_the_model_options_say_what_they_are():
    top = run_cli("--help")
    assert top.returncode == 0 and "``" not in top.stdout
    help_text = " ".join(run_cli("simulate", "--help").stdout.split())
    assert "dimensionless" in help_text
    assert "friction coefficient h2 of forward motion (2h = 2 h2 where x' > 0)" in help_text
    assert "friction coefficient h1 of backward motion and rest" in help_text
    assert "studies.design (the paper's map)" in " ".join(
        run_cli("design", "--help").stdout.split()
    )


@pytest.mark.parametrize(
    ("words", "said"),
    [
        (
            ["design", "--h2", "0.05", "--out", "m.parquet"],
            "piperobot design: error: unrecognized arguments: --h2 0.05; did you mean "
            "--h-ratio (the map sets h2 = h_ratio * h1 at each point)?",
        ),
        (
            [
                "simulate",
                "--steps-per-period",
                "40",
                "--method",
                "improved",
                "--perods",
                "2",
                "--out",
                "a.parquet",
            ],
            "piperobot simulate: error: unrecognized arguments: --perods 2; "
            "did you mean --periods?",
        ),
        (
            ["exact", "--out", "e.parquet", "extra"],
            "piperobot exact: error: unrecognized arguments: extra",
        ),
    ],
)
def test_an_unknown_option_names_the_command_and_the_option_meant(tmp_path, words, said):
    ran = run_cli(*words, cwd=tmp_path)
    assert ran.returncode == 2 and ran.stderr == said + "\n"
    assert not list(tmp_path.iterdir())


@pytest.mark.parametrize(
    ("words", "out", "suffix"),
    [
        (["simulate", "--steps-per-period", "40", "--method", "improved"], "a.csv", ".parquet"),
        (["exact"], "e.json", ".parquet"),
        (["design", "--omega-num", "2"], "map.csv", ".parquet"),
        (["schema"], "s.yaml", ".json"),
    ],
)
def test_out_refuses_a_suffix_that_is_not_the_files_before_any_work(tmp_path, words, out, suffix):
    ran = run_cli(*words, "--out", out, cwd=tmp_path)
    assert ran.returncode == 2
    assert ran.stderr.endswith(
        f"error: --out: {out} does not end in {suffix}, the kind of file written here\n"
    )
    assert not list(tmp_path.iterdir())


@pytest.mark.sweep
def test_advise_prints_the_cheapest_setting_of_each_series_per_target_and_writes_them(tmp_path):
    out = tmp_path / "advice.csv"
    model = ["--h1", "0.2", "--h2", "0.05", "--f", "2"]
    ran = run_cli("advise", "--periods", "1", "--repeats", "1", *model, "--out", str(out))
    assert ran.returncode == 0, ran.stderr
    verdicts = [line for line in ran.stdout.splitlines() if line.startswith("To 1e-")]
    assert [v.split(":")[0] for v in verdicts] == [f"To 1e-0{k}" for k in range(2, 7)]
    assert ran.stderr.count("piperobot advise: ") == 7  # a line per part of the study
    rows = pd.read_csv(out)
    assert rows["target"].drop_duplicates().tolist() == [1e-2, 1e-3, 1e-4, 1e-5, 1e-6]
    # every setting named reaches its target, in calls and in CPU time alike
    for error in ("calls_error", "time_error"):
        reached = rows[rows[error].notna()]
        assert (reached[error] <= reached["target"]).all() and len(reached) > 20
    mine = rows[rows["label"] == "improved Newmark"]
    assert mine["calls_setting"].str.fullmatch(r"N = \d+").all()
    # the calls are the same in a second run; only CPU times may differ
    again = tmp_path / "again.csv"
    run_cli("advise", "--periods", "1", "--repeats", "1", *model, "--out", str(again))
    assert pd.read_csv(again)["rhs_calls"].equals(rows["rhs_calls"])


@pytest.mark.parametrize(
    "args, said",
    [
        (["--out", "advice.parquet"], "--out: advice.parquet does not end in .csv"),
        (["--h1", "-1"], "--h1"),
        (["--repeats", "0"], "--repeats"),
    ],
)
def test_advise_refuses_a_bad_option_in_one_line_before_any_work(tmp_path, args, said):
    ran = run_cli("advise", *args, cwd=tmp_path)
    assert ran.returncode == 2 and ran.stdout == ""
    (line,) = ran.stderr.splitlines()
    assert line.startswith("piperobot advise: error: ") and said in line
    assert list(tmp_path.iterdir()) == []
