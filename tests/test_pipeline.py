"""The Snakemake pipeline end to end, in copies of this checkout.

These tests run real pipelines (about a minute in all) and need TeX for the
PDF, as `.ci/run` installs it: without latexmk the rebuild with
``paper.pdf: always`` fails, and so do they.
"""

import json
import os
import shutil
import signal
import subprocess
import time
from pathlib import Path

import pandas as pd
import pytest
from checkout import REPO, checkout

from piperobot.cli import main
from piperobot.config import PipelineConfig, config_schema, load_config_file
from piperobot.metrics import compare_metrics

NO_PDF = "paper: {pdf: never}\n"
EXTRA_CASE = "cases:\n  extra:\n    - {steps_per_period: 160, method: improved}\n"


def snakemake(cwd: Path, *args: str, check: bool = True) -> subprocess.CompletedProcess:
    result = subprocess.run(
        ["snakemake", "-c2", *args], cwd=cwd, capture_output=True, text=True, timeout=900
    )
    if check and result.returncode != 0:
        raise AssertionError(f"snakemake {args} failed:\n{result.stdout}\n{result.stderr}")
    return result


def result_files(root: Path) -> dict[str, bytes]:
    results = root / "results"
    return {
        str(p.relative_to(results)): p.read_bytes()
        for p in sorted(results.rglob("*"))
        if p.is_file() and "logs" not in p.relative_to(results).parts
    }


def planned_jobs(cwd: Path, *args: str) -> dict[str, int]:
    """Rule name -> job count that a dry run would execute."""
    out = snakemake(cwd, "-n", "--quiet", "rules", *args).stdout
    jobs = {}
    for line in out.splitlines():
        parts = line.split()
        if len(parts) == 2 and parts[1].isdigit() and parts[0] not in ("total", "job"):
            jobs[parts[0]] = int(parts[1])
    return jobs


@pytest.fixture(scope="module")
def two_builds(tmp_path_factory):
    """The whole paper built twice, in two folders, PDF included."""
    roots = []
    for name in ("first", "second"):
        root = checkout(tmp_path_factory.mktemp(name) / "piperobot")
        (root / "always.yaml").write_text("paper: {pdf: always}\n")
        snakemake(root, "--configfile", "always.yaml")
        roots.append(root)
    return roots


def test_config_yaml_is_the_models_default():
    assert load_config_file(REPO / "config.yaml") == PipelineConfig()


def test_committed_schema_matches_the_models():
    committed = json.loads((REPO / "config.schema.json").read_text())
    assert committed == config_schema()


def test_check_config(tmp_path, capsys):
    assert main(["check-config", str(REPO / "config.yaml")]) == 0
    assert "4 cases" in capsys.readouterr().out
    bad = tmp_path / "bad.yaml"
    bad.write_text("cases:\n  grid: {steps_per_period: [40, 0]}\nmodel: {h2: .nan}\n")
    assert main(["check-config", str(bad)]) == 2
    err = capsys.readouterr().err
    assert "cases.grid.steps_per_period[1]: Input should be greater than 0" in err
    assert "model.h2: Input should be a finite number" in err


def test_bad_config_stops_the_dry_run_before_anything_is_written(tmp_path):
    root = checkout(tmp_path / "piperobot")
    (root / "bad.yaml").write_text("cases:\n  grid: {steps_per_period: [40, -80]}\n")
    result = snakemake(root, "-n", "--configfile", "bad.yaml", check=False)
    assert result.returncode != 0
    output = result.stdout + result.stderr
    assert "config error: cases.grid.steps_per_period[1]: Input should be greater than 0" in output
    assert "Traceback" not in output
    assert not (root / "results").exists()


def test_rebuilds_are_identical_to_the_byte(two_builds):
    first, second = (result_files(root) for root in two_builds)
    assert "paper/main.pdf" in first
    expected = {f"figures/fig{n:02d}.{ext}" for n in range(1, 13) for ext in ("pdf", "png")}
    assert expected <= set(first)
    assert first.keys() == second.keys()
    assert [name for name in first if first[name] != second[name]] == []


def test_metrics_match_the_committed_baseline(two_builds):
    new = pd.read_csv(two_builds[0] / "results" / "metrics.csv")
    baseline = pd.read_csv(REPO / "tests" / "baseline" / "metrics.csv")
    assert list(new.case) == [
        "n40-conventional",
        "n40-improved",
        "n80-conventional",
        "n80-improved",
    ]
    assert compare_metrics(new, baseline).empty


def test_second_run_has_nothing_to_do(two_builds):
    assert planned_jobs(two_builds[0], "--configfile", "always.yaml") == {}


def test_a_new_case_is_a_config_edit(two_builds):
    root = two_builds[0]
    (root / "extra.yaml").write_text(NO_PDF + EXTRA_CASE)
    # only the new case's jobs and the aggregates run
    assert planned_jobs(root, "--configfile", "extra.yaml") == {
        "all": 1,
        "compute_metrics": 1,
        "make_tables": 1,
        "plot_case_5": 1,
        "simulate_case": 1,
    }
    snakemake(root, "--configfile", "extra.yaml")
    results = root / "results"
    assert (results / "simulations" / "n160-improved.parquet").is_file()
    metrics = pd.read_csv(results / "metrics.csv")
    assert list(metrics.case)[-1] == "n160-improved"
    assert metrics.set_index("case").at["n160-improved", "n_crossings"] == 19
    for n in (13, 14, 15):
        assert (results / "figures" / f"fig{n}.pdf").is_file()
    table = (results / "tables" / "metrics.tex").read_text()
    assert r"$T = 2\pi/160$" in table
    assert r"\label{fig:15}" in (results / "tables" / "figures.tex").read_text()


def test_editing_one_case_reruns_only_that_case(two_builds):
    root = two_builds[0]
    edited = EXTRA_CASE.replace("improved}", "improved, model: {h2: 0.2}}")
    (root / "edited.yaml").write_text(NO_PDF + edited)
    jobs = planned_jobs(root, "--configfile", "edited.yaml")
    assert jobs == {
        "all": 1,
        "compute_metrics": 1,
        "make_tables": 1,
        "plot_case_5": 1,
        "simulate_case": 1,
    }


def test_killed_run_leaves_nothing_trusted_and_resumes(tmp_path, two_builds):
    root = checkout(tmp_path / "piperobot")
    (root / "nopdf.yaml").write_text(NO_PDF)
    run = subprocess.Popen(
        ["snakemake", "-c2", "--configfile", "nopdf.yaml"],
        cwd=root,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        start_new_session=True,
    )
    simulations = root / "results" / "simulations"
    deadline = time.monotonic() + 120
    while not any(simulations.glob("*.parquet")) and time.monotonic() < deadline:
        time.sleep(0.05)
    time.sleep(0.5)
    os.killpg(run.pid, signal.SIGKILL)  # as hard as a power loss: no clean-up at all
    run.wait()
    partial = result_files(root)
    assert "metrics.csv" not in partial, "killed too late to test anything"
    # the lock of the killed run must be lifted by hand; then one run finishes
    snakemake(root, "--unlock")
    snakemake(root, "--configfile", "nopdf.yaml")
    resumed = result_files(root)
    reference = result_files(two_builds[1])
    reference.pop("paper/main.pdf")
    assert resumed.keys() == reference.keys()
    assert [name for name in resumed if resumed[name] != reference[name]] == []


def test_lint_leaves_only_the_documented_warnings(two_builds):
    out = snakemake(two_builds[0], "--lint", check=False)
    warnings = {
        line.strip().split(" in line ")[0]
        for line in (out.stdout + out.stderr).splitlines()
        if line.strip().startswith("* ")
    }
    # both explained in the README
    assert warnings == {
        "* Specify a conda environment or container for each rule.:",
        "* Environment variable PYTHONPATH used but not asserted with envvars directive",
    }


def test_html_report_holds_every_figure_with_its_caption(two_builds):
    root = two_builds[1]
    snakemake(root, "--configfile", "always.yaml", "--report", "results/report.html")
    html = (root / "results" / "report.html").read_text()
    for n in range(1, 13):
        assert f"fig{n:02d}.png" in html
    for caption in (
        "Dynamics of the pipe robot",
        "Phase trajectories of the pipe robot",
        "Force of viscous friction P",
    ):
        assert caption in html


def _without_tex(root: Path, *args: str) -> subprocess.CompletedProcess:
    """A dry run with a PATH that holds Python and snakemake but no latexmk."""
    python_bin = str(Path(shutil.which("snakemake")).parent)
    env = dict(os.environ, PATH=python_bin)
    assert shutil.which("latexmk", path=python_bin) is None
    return subprocess.run(
        ["snakemake", "-n", "--quiet", "rules", *args],
        cwd=root,
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
    )


def test_pdf_modes_without_tex(tmp_path):
    root = checkout(tmp_path / "piperobot")
    auto = _without_tex(root)
    assert auto.returncode == 0
    notes = [line for line in auto.stderr.splitlines() if line.startswith("paper.pdf:")]
    assert len(notes) == 1 and "apt-get install latexmk" in notes[0]
    assert "build_paper" not in auto.stdout and "make_tables" in auto.stdout
    (root / "always.yaml").write_text("paper: {pdf: always}\n")
    always = _without_tex(root, "--configfile", "always.yaml")
    assert always.returncode != 0
    assert "paper.pdf is 'always' but latexmk is not installed" in always.stderr
