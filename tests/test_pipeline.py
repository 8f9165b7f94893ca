"""The Snakemake pipeline end to end, in copies of this checkout.

These tests run real pipelines (a few minutes in all) with the snakemake of
the environment that runs the tests, and need TeX for the PDF, as
`scripts/setup.sh` installs it: without latexmk the rebuilds with
``paper.pdf: always`` fail, and so do they. Most build the small study of
``tests/small.yaml`` (``small_builds``, ``small_checkout``); those that read
the paper itself share one full build (``paper_build``, tests/conftest.py).
Each test that runs Snakemake is marked ``pipeline``; those that compare
committed files with the models take milliseconds and run in the quick
loop, where a stale ``config.schema.json`` shows at once.
"""

import json
import os
import re
import select
import shutil
import signal
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pandas as pd
import pytest
from builds import (
    ALWAYS,
    EXTRA_CASE,
    NO_PDF,
    SNAKEMAKE,
    built_copy,
    planned_jobs,
    result_files,
    small_checkout,
    snakemake,
)
from checkout import REPO, checkout

from piperobot.atomic import _temporary_prefix
from piperobot.baseline import compare_metrics, read_metrics_table
from piperobot.cli import main
from piperobot.config import PAPER_CASES, PipelineConfig, config_schema
from piperobot.configfile import load_config_files, plan_config_files
from piperobot.latex.pdf import FINAL_LOG_MARK
from piperobot.outputs import figure_numbers, study_figure_names
from piperobot.plan import builds_pdf

#: The study figures of the default config, which follow the paper's twelve.
STUDY_NAMES = study_figure_names([40, 80], True)


def test_config_yaml_is_the_models_default():
    assert load_config_files([REPO / "config.yaml"]) == PipelineConfig()


def test_committed_schema_matches_the_models():
    committed = json.loads((REPO / "config.schema.json").read_text())
    assert committed == config_schema()


@pytest.mark.pipeline
def test_bad_config_stops_the_dry_run_before_anything_is_written(tmp_path):
    root = checkout(tmp_path / "piperobot")
    (root / "bad.yaml").write_text("cases:\n  grid: {steps_per_period: [40, -80]}\n")
    result = snakemake(root, "-n", "--configfile", "bad.yaml", check=False)
    assert result.returncode != 0
    output = result.stdout + result.stderr
    assert "config error: cases.grid.steps_per_period[1]: Input should be greater than 0" in output
    assert "Traceback" not in output
    assert not (root / "results").exists()


@pytest.mark.pipeline
def test_numbers_given_with_config_are_numbers_and_a_bad_one_is_refused(tmp_path):
    root = checkout(tmp_path / "piperobot")
    # Snakemake hands the nested values over as text; they plan as numbers
    jobs = planned_jobs(root, "--config", "model={h1: 0.2, h2: 5.0e-2, x0: -1}")
    assert jobs["compute_workprecision"] == 1 and jobs["simulate_case"] == 4
    result = snakemake(root, "-n", "--config", "model={h1: abc}", check=False)
    lines = (result.stdout + result.stderr).strip().splitlines()
    assert result.returncode != 0 and "Traceback" not in result.stderr
    assert lines[-1] == "config error: model.h1: Input should be a valid number (got 'abc')"


#: Configs whose dry runs the plan's job table must match rule by rule: every
#: rule of the Snakefile has jobs in one of them, and none where the plan has none.
JOB_CONFIGS = {
    "config.yaml": "",
    "sweep.yaml": "cases:\n  chunk_size: 25\n  extra:\n"
    + "".join(
        f"    - {{name: s{k}, steps_per_period: {30 + k}, method: improved, "
        f"figures: {str(k < 2).lower()}}}\n"
        for k in range(60)
    ),
    "extra.yaml": EXTRA_CASE
    + "    - {name: quiet, T: 0.1, method: conventional, figures: false}\n",
    "design.yaml": "studies: {design: {chunk_size: 100}}\n",
    # a grid of no steps, and one of steps and no method: no errors or residual figure
    "nogrid.yaml": NO_PDF
    + "cases:\n  grid: {steps_per_period: []}\n  extra:\n"
    + "    - {name: mine, steps_per_period: 30, method: improved}\n"
    + "    - {name: quiet, steps_per_period: 31, method: improved, figures: false}\n",
    "nomethod.yaml": NO_PDF
    + "cases:\n  grid: {steps_per_period: [40], method: []}\n  extra:\n"
    + "    - {name: mine, steps_per_period: 30, method: improved}\n",
    "timing.yaml": "studies: {workprecision: {timing: true}}\n",
    "never.yaml": NO_PDF,
    # a sweep over two axes: one chunk, a figure against each
    "swept.yaml": "cases:\n  sweep:\n    - {name: w, model: {omega: [0.5, 1.0], f: [1.0, 2.0]}, "
    "steps_per_period: 40}\n",
}


@pytest.mark.pipeline
def test_the_plans_job_table_is_what_snakemake_plans(tmp_path):
    root = checkout(tmp_path / "piperobot")
    for name, text in JOB_CONFIGS.items():
        if text:
            (root / name).write_text(text)
    # two dry runs at a time (a dry run takes no lock): each is a process of imports
    with ThreadPoolExecutor(2) as pool:
        dry_runs = pool.map(lambda name: planned_jobs(root, "--configfile", name), JOB_CONFIGS)
    totals = {}
    for name, planned in zip(JOB_CONFIGS, dry_runs, strict=True):
        plan = plan_config_files([root / "config.yaml", root / name])
        assert planned == plan.jobs(pdf=builds_pdf(plan.config.paper.pdf)), name
        totals[name] = sum(planned.values())
    # the table's shape: chunks are one job each, and a grid without cases draws nothing
    assert totals["sweep.yaml"] == totals["config.yaml"] + 3 * 2 + 3
    assert totals["design.yaml"] == totals["config.yaml"] + 16 - 1
    assert totals["timing.yaml"] == totals["config.yaml"]
    assert totals["never.yaml"] == totals["config.yaml"] - int(builds_pdf("auto"))
    assert totals["nogrid.yaml"] == totals["never.yaml"] - 4 * 3 - 2 - 1 + 3 + 1
    assert totals["nomethod.yaml"] == totals["nogrid.yaml"] - 1
    assert totals["swept.yaml"] == totals["config.yaml"] + 1 + 2


@pytest.mark.pipeline
def test_rebuilds_are_identical_to_the_byte(small_builds):
    first, second = (result_files(root) for root in small_builds)
    assert "paper/main.pdf" in first
    expected = {
        f"figures/{case}/{kind}.{ext}"
        for case in PipelineConfig().case_list()
        for kind in ("dynamics", "phase", "force")
        for ext in ("pdf", "png")
    }
    assert expected <= set(first)
    assert {"figures/studies/errors-n40.pdf", "figures/studies/convergence.png"} <= set(first)
    assert {
        "studies/sensitivity/ratios.csv",
        "studies/sensitivity/summary.csv",
        "studies/workprecision/cost.csv",
        "studies/design/switch-offsets.csv",
        "figures/studies/sensitivity.pdf",
        "figures/studies/workprecision.png",
        "figures/studies/design-sawtooth.pdf",
    } <= set(first)
    # the default build is untimed: nothing in it differs from machine to machine
    assert "studies/workprecision/timings.csv" not in first
    assert "figures/studies/workprecision-time.pdf" not in first
    assert first.keys() == second.keys()
    assert [name for name in first if first[name] != second[name]] == []
    # nothing of the LaTeX build is left behind
    assert not (small_builds[0] / "results" / "paper" / ".build").exists()


@pytest.mark.pipeline
def test_the_build_prints_a_few_lines_a_job(small_builds):
    output = (small_builds[0] / "build-output.txt").read_text()
    jobs = sum(planned_jobs_from(output).values())
    lines = output.splitlines()
    # a line as each job starts, naming it, one as it ends with the count done
    # (profiles/default's logger); the job table and a few lines of Snakemake's
    started = [line for line in lines if line.startswith("started  ")]
    finished = [line for line in lines if line.startswith("finished ")]
    assert len(started) == len(finished) == jobs, output
    assert "started  simulate_case n40-improved (" in output
    assert finished[-1] == f"finished all: {jobs} of {jobs} steps (100%) done"
    assert len(lines) <= 2 * jobs + jobs // 2 + 30, output
    assert "input:" not in output and '"model"' not in output
    # the build's last line is piperobot's, naming the PDF
    assert lines[-1].startswith("piperobot: done: results/paper/main.pdf, results/metrics.csv")


def planned_jobs_from(output: str) -> dict[str, int]:
    table = output.split("Job stats:")[1].split("\n\n")[0]
    rows = [line.split() for line in table.splitlines()[3:]]
    return {r[0]: int(r[1]) for r in rows if len(r) == 2 and r[0] != "total"}


@pytest.mark.pipeline
def test_the_pdf_has_no_bitmap_fonts(paper_build):
    fonts = subprocess.run(
        ["pdffonts", str(paper_build / "results" / "paper" / "main.pdf")],
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    assert "Type 1" in fonts
    assert "Type 3" not in fonts, fonts


@pytest.mark.pipeline
def test_the_last_latex_pass_has_no_overfull_box_and_no_undefined_reference(paper_build):
    log = (paper_build / "results" / "logs" / "build_paper.log").read_text()
    final = log.split(FINAL_LOG_MARK, 1)[1]
    assert "Output written on main.pdf" in final  # the last pass's own log
    overfull = [float(pt) for pt in re.findall(r"Overfull \\[hv]box \(([\d.]+)pt too", final)]
    assert [pt for pt in overfull if pt > 1.0] == []
    assert not re.search(r"(Reference|Citation) `[^']*' on page \d+ undefined", final)
    assert "There were undefined references" not in final


@pytest.mark.pipeline
def test_the_sensitivity_summary_gives_the_reference_medians(paper_build):
    # spec section 10 and issue 14: commensurate set, to two digits
    summary = pd.read_csv(paper_build / "results" / "studies" / "sensitivity" / "summary.csv")
    medians = summary[summary["set"] == "commensurate"].set_index("metric")["median"]
    reference = {
        "force_error_origin": 151.5,
        "force_error_later": 129.6,
        "max_abs_x_error": 3.57,
        "drift_per_period_error": 3.98,
    }
    for metric, value in reference.items():
        assert f"{medians[metric]:.2g}" == f"{value:.2g}", metric


@pytest.mark.pipeline
def test_event_located_solvers_reach_1e_8_and_every_series_has_six_settings(paper_build):
    cost = pd.read_csv(paper_build / "results" / "studies" / "workprecision" / "cost.csv")
    assert cost.groupby("label").size().min() >= 6
    located = cost[(cost["integrator"] == "solve_ivp") & cost["events"]]
    assert (located.groupby("method")["max_abs_x_error"].min() <= 1e-8).all()


@pytest.mark.pipeline
def test_metrics_match_the_committed_baseline(paper_build):
    results = paper_build / "results"
    new = read_metrics_table(results / "metrics.csv")
    baseline = read_metrics_table(REPO / "tests" / "baseline" / "metrics.csv")
    assert list(new) == list(PAPER_CASES)
    assert compare_metrics(new, baseline).empty
    errors = read_metrics_table(results / "studies" / "convergence" / "errors.csv")
    committed = read_metrics_table(REPO / "tests" / "baseline" / "convergence-errors.csv")
    assert compare_metrics(errors, committed).empty


@pytest.mark.pipeline
def test_second_run_has_nothing_to_do(small_builds):
    assert planned_jobs(small_builds[0], "--configfile", "always.yaml") == {}


@pytest.mark.pipeline
def test_every_documented_output_is_a_target(small_builds, tmp_path):
    root = small_checkout(tmp_path / "piperobot")
    shutil.copytree(small_builds[0] / "results", root / "results")
    shutil.copytree(small_builds[0] / ".snakemake", root / ".snakemake")
    (root / "always.yaml").write_text(ALWAYS)
    # a finished checkout copied elsewhere is up to date there
    assert planned_jobs(root, "--configfile", "always.yaml") == {}
    (root / "results" / "metrics" / "n80-conventional.json").unlink()
    jobs = planned_jobs(root, "--configfile", "always.yaml")
    assert jobs["compute_metrics"] == 1 and "simulate_case" not in jobs


@pytest.mark.pipeline
def test_the_latex_build_of_a_killed_run_is_cleaned(tmp_path, small_builds):
    root = small_checkout(tmp_path / "piperobot")
    shutil.copytree(small_builds[0] / "results", root / "results")
    shutil.copytree(small_builds[0] / ".snakemake", root / ".snakemake")
    (root / "always.yaml").write_text(ALWAYS)
    stale = root / "results" / "paper" / ".build"
    stale.mkdir()
    (stale / "main.aux").write_text("left by a build that was killed")
    pdf = (root / "results" / "paper" / "main.pdf").read_bytes()
    snakemake(root, "--forcerun", "build_paper", "--configfile", "always.yaml")
    assert not stale.exists()
    assert (root / "results" / "paper" / "main.pdf").read_bytes() == pdf


@pytest.mark.pipeline
def test_a_sweep_runs_in_a_chunk_job_and_its_rows_carry_their_parameters(small_builds, tmp_path):
    root = built_copy(small_builds, tmp_path / "piperobot")
    (root / "sweep.yaml").write_text(
        NO_PDF + "cases:\n  sweep:\n    - {name: w, model: {omega: [0.5, 2.0]}, "
        "steps_per_period: 40, method: [conventional, improved]}\n"
    )
    jobs = planned_jobs(root, "--configfile", "sweep.yaml")
    assert jobs["simulate_chunk_0"] == 1 and "simulate_case" not in jobs
    snakemake(root, "--configfile", "sweep.yaml")
    metrics = pd.read_csv(root / "results" / "metrics.csv")
    swept = metrics[metrics["case"].str.startswith("w-")]
    assert swept["case"].tolist() == ["w-0000", "w-0001", "w-0002", "w-0003"]
    assert swept["omega"].tolist() == [0.5, 0.5, 2.0, 2.0]
    assert swept["method"].tolist() == ["conventional", "improved"] * 2
    assert (swept["steps_per_period"] == 40).all() and (swept["n_steps"] > 0).all()
    # a sweep is summarised by metrics.csv, not by rows of the long tables
    assert "w-0000" not in (root / "results" / "tables" / "tables.tex").read_text()


@pytest.mark.pipeline
def test_a_study_in_its_own_folder_leaves_results_alone_and_lists_what_it_no_longer_makes(
    small_builds, tmp_path
):
    root = built_copy(small_builds, tmp_path / "piperobot")
    before = result_files(root)
    sweep = (
        "cases:\n  sweep:\n    - {name: scan, model: {omega: {start: 0.5, stop: 2.0, num: 3}}, "
        "steps_per_period: [40, 80], method: [conventional, improved]}\n"
    )
    (root / "mine.yaml").write_text(NO_PDF + "output_dir: results-mine\n" + sweep)
    done = snakemake(root, "--configfile", "mine.yaml")
    assert result_files(root) == before  # not a byte of results/ changed
    mine = root / "results-mine"
    assert (mine / "logs" / "make_tables.log").is_file()
    for ext in ("pdf", "png"):
        assert (mine / "figures" / "sweeps" / "scan" / f"omega.{ext}").is_file()
    metrics = pd.read_csv(mine / "metrics.csv")
    assert (
        metrics[metrics["case"].str.startswith("scan-")]["omega"].tolist()
        == [0.5] * 4 + [1.25] * 4 + [2.0] * 4
    )
    last = done.stderr.strip().splitlines()
    summary = next(line for line in last if line.startswith("piperobot: done:"))
    assert "no PDF (paper.pdf is never), results-mine/metrics.csv" in summary
    assert "--report results-mine/report.html" in summary
    # a smaller sweep: the files of the cases it dropped are listed, not deleted
    (root / "mine.yaml").write_text(
        NO_PDF + "output_dir: results-mine\n" + sweep.replace("num: 3", "num: 2")
    )
    done = snakemake(root, "--configfile", "mine.yaml")
    line = next(x for x in done.stderr.splitlines() if "not made by this config" in x)
    assert line.startswith("piperobot: 8 files under results-mine/")
    listed = (mine / "logs" / "stale-files.txt").read_text().split()
    assert "results-mine/metrics/scan-0011.json" in listed and len(listed) == 8
    assert all((root / path).is_file() for path in listed)
    assert "xargs rm -- < results-mine/logs/stale-files.txt" in line
    # the figure of the smaller sweep's two values of omega
    assert (mine / "figures" / "sweeps" / "scan" / "omega.pdf").is_file()


@pytest.mark.pipeline
def test_a_new_case_is_a_config_edit(small_builds):
    root = small_builds[0]
    (root / "extra.yaml").write_text(NO_PDF + EXTRA_CASE)
    # only the new case's jobs and the aggregates run
    assert planned_jobs(root, "--configfile", "extra.yaml") == {
        "all": 1,
        "compute_metrics": 1,
        "make_tables": 1,
        "plot_case": 1,
        "simulate_case": 1,
    }
    built = snakemake(root, "--configfile", "extra.yaml")
    results = root / "results"
    assert (results / "simulations" / "n160-improved.parquet").is_file()
    # the build's last line of its own says what it made, and why there is no PDF
    said = [line for line in built.stderr.splitlines() if line.startswith("piperobot: done")]
    assert said == [
        "piperobot: done: no PDF (paper.pdf is never), results/metrics.csv; the HTML "
        "report: snakemake --report results/report.html"
    ]
    metrics = pd.read_csv(results / "metrics.csv")
    assert list(metrics.case)[-1] == "n160-improved"
    extra = metrics.set_index("case").loc["n160-improved"]
    assert extra["n_crossings"] == extra["n_crossings_exact"]
    for kind in ("dynamics", "phase", "force"):
        assert (results / "figures" / "n160-improved" / f"{kind}.pdf").is_file()
    assert r"\texttt{n160-improved}" in (results / "tables" / "tables.tex").read_text()
    figures = (results / "tables" / "figures.tex").read_text()
    # after the paper's twelve and the study figures
    first = figure_numbers([*PAPER_CASES, "n160-improved"], STUDY_NAMES)["n160-improved/dynamics"]
    assert first == 12 + len(STUDY_NAMES) + 1
    assert rf"\setcounter{{figure}}{{{first - 1}}}" in figures
    assert r"\casefigures{n160-improved}" in (results / "tables" / "appendix.tex").read_text()


@pytest.mark.pipeline
def test_editing_one_case_reruns_only_that_case(small_builds):
    root = small_builds[0]
    edited = EXTRA_CASE.replace("improved}", "improved, model: {h2: 0.2}}")
    (root / "edited.yaml").write_text(NO_PDF + edited)
    jobs = planned_jobs(root, "--configfile", "edited.yaml")
    assert jobs == {
        "all": 1,
        "compute_metrics": 1,
        "make_tables": 1,
        "plot_case": 1,
        "simulate_case": 1,
    }


CHUNKED = """\
cases:
  chunk_size: 2
  extra:
    - {name: drawn, steps_per_period: 50, method: improved, model: {h2: 0.2}}
    - {name: chunked, steps_per_period: 50, method: improved, model: {h2: 0.2}, figures: false}
    - {name: other, steps_per_period: 30, method: conventional, figures: false}
    - {name: third, T: 0.05, method: improved, model: {v0: 0.5}, figures: false}
"""


@pytest.mark.pipeline
def test_cases_without_figures_run_in_chunks_that_write_the_same_files(tmp_path, small_builds):
    root = built_copy(small_builds, tmp_path / "piperobot")
    (root / "chunked.yaml").write_text(NO_PDF + CHUNKED)
    assert planned_jobs(root, "--configfile", "chunked.yaml") == {
        "all": 1,
        "compute_metrics": 1,
        "make_tables": 1,
        "plot_case": 1,
        "simulate_case": 1,
        "simulate_chunk_0": 1,
        "simulate_chunk_1": 1,
    }
    snakemake(root, "--configfile", "chunked.yaml")
    results = root / "results"
    # the same case twice: "drawn" in jobs of its own, "chunked" in chunk 0
    for folder, ext in (("simulations", "parquet"), ("metrics", "json")):
        ours = (results / folder / f"drawn.{ext}").read_bytes()
        assert (results / folder / f"chunked.{ext}").read_bytes() == ours
    assert not (results / "figures" / "chunked").exists()
    assert list(pd.read_csv(results / "metrics.csv").case)[-3:] == ["chunked", "other", "third"]
    assert planned_jobs(root, "--configfile", "chunked.yaml") == {}
    # editing a case reruns its chunk and the table, nothing else
    edited = CHUNKED.replace("{v0: 0.5}", "{v0: 0.4}")
    (root / "edited.yaml").write_text(NO_PDF + edited)
    assert planned_jobs(root, "--configfile", "edited.yaml") == {
        "all": 1,
        "make_tables": 1,
        "simulate_chunk_1": 1,
    }


@pytest.mark.pipeline
def test_a_case_in_front_of_the_grid_redraws_no_other_figure(tmp_path, small_builds):
    root = built_copy(small_builds, tmp_path / "piperobot")
    figures = root / "results" / "figures"
    before = {p: p.stat().st_mtime_ns for p in figures.glob("n*/*")}
    (root / "front.yaml").write_text(NO_PDF + "cases: {grid: {steps_per_period: [20, 40, 80]}}\n")
    snakemake(root, "--configfile", "front.yaml")
    assert (figures / "n20-improved" / "force.pdf").is_file()
    after = {p: p.stat().st_mtime_ns for p in before}
    assert after == before
    # the paper's own cases keep Figs 1-12 whatever comes before them in the config
    text = (root / "results" / "tables" / "figures.tex").read_text()
    block = text.split(r"\@namedef{casefig@n40-conventional}")[1]
    assert block.split("\n")[1].startswith(r"\setcounter{figure}{0}")
    block = text.split(r"\@namedef{casefig@n20-conventional}")[1]
    studies = study_figure_names([20, 40, 80], True)  # one errors figure more, for n20
    numbers = figure_numbers([*PAPER_CASES, "n20-conventional"], studies)
    first = numbers["n20-conventional/dynamics"]
    assert first == 12 + len(studies) + 1
    assert block.split("\n")[1].startswith(rf"\setcounter{{figure}}{{{first - 1}}}")


@pytest.mark.pipeline
def test_killed_run_leaves_nothing_trusted_and_resumes(tmp_path, small_builds):
    # the jobs load tests/hooks from the copy's src (the Snakefile puts it on
    # their PYTHONPATH): the one that writes n40-improved.parquet stops as it
    # is about to rename its finished temporary, and says so; the run is
    # killed then, with a write in progress and the metrics table unmade
    # (a poll and two sleeps guessed this moment, and a slow machine could
    # pass it: "killed too late to test anything")
    # a finished build with one case and the table to make again: only
    # their jobs run, and the PDF the run leaves alone
    root = built_copy(small_builds, tmp_path / "piperobot")
    for made in ("simulations/n40-improved.parquet", "metrics/n40-improved.json", "metrics.csv"):
        (root / "results" / made).unlink()
    (root / "nopdf.yaml").write_text(NO_PDF)
    hook = root / "src" / "sitecustomize.py"
    shutil.copy(REPO / "tests" / "hooks" / "sitecustomize.py", hook)
    report = tmp_path / "report"
    os.mkfifo(report)
    reader = os.open(report, os.O_RDWR)  # never blocks, and never at its end
    env = dict(
        os.environ,
        PIPEROBOT_TEST_HOLD_REPLACE="n40-improved.parquet",
        PIPEROBOT_TEST_REPORT=str(report),
    )
    run = subprocess.Popen(
        [*SNAKEMAKE, "-c2", "--configfile", "nopdf.yaml"],
        cwd=root,
        env=env,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        start_new_session=True,
    )
    try:
        ready, _, _ = select.select([reader], [], [], 600)  # a hang guard, not the test
        assert ready and os.read(reader, 100) == b"ready to replace n40-improved.parquet\n"
    finally:
        os.killpg(run.pid, signal.SIGKILL)  # as hard as a power loss: no clean-up at all
        run.wait()
        os.close(reader)
    hook.unlink()
    samples = root / "results" / "simulations" / "n40-improved.parquet"
    # the mistakes caught: a half-written file under its final name, a table
    # made from a case that was never finished, or a resumed run that trusts
    # what the killed one left (the temporary is still there)
    assert not samples.exists()
    assert len(list(samples.parent.glob(f"{_temporary_prefix(samples)}*.tmp"))) == 1
    assert "metrics.csv" not in result_files(root)
    # the lock of the killed run must be lifted by hand; then one run finishes
    snakemake(root, "--unlock")
    snakemake(root, "--configfile", "nopdf.yaml")
    resumed = result_files(root)
    reference = result_files(small_builds[1])
    assert resumed.keys() == reference.keys()
    assert [name for name in resumed if resumed[name] != reference[name]] == []


@pytest.mark.pipeline
def test_a_failing_job_logs_its_traceback_and_says_where(tmp_path):
    root = checkout(tmp_path / "piperobot")
    (root / "nopdf.yaml").write_text(NO_PDF)
    snakemake(root, "results/simulations/n40-improved.parquet", "--configfile", "nopdf.yaml")
    # a corrupt input: the job that reads it fails, names the file and the way out
    samples = root / "results" / "simulations" / "n40-improved.parquet"
    samples.write_bytes(samples.read_bytes()[:-200])
    result = snakemake(
        root, "results/metrics/n40-improved.json", "--configfile", "nopdf.yaml", check=False
    )
    assert result.returncode != 0
    output = result.stdout + result.stderr
    assert "delete it and run again" in output and str(samples.relative_to(root)) in output
    log = (root / "results" / "logs" / "compute_metrics" / "n40-improved.log").read_text()
    assert "Traceback (most recent call last)" in log and "InputError" in log
    # a plot log holds our lines only, not every font fontTools subsets
    snakemake(root, "results/figures/n80-improved/force.pdf", "--configfile", "nopdf.yaml")
    plot_log = (root / "results" / "logs" / "plot_case" / "n80-improved.log").read_text()
    assert len(plot_log.splitlines()) == 4 and "done in" in plot_log, plot_log


@pytest.mark.pipeline
def test_another_grid_is_refused_before_any_job_unless_the_pdf_is_off(tmp_path, small_builds):
    root = checkout(tmp_path / "piperobot")
    (root / "grid.yaml").write_text("cases: {grid: {steps_per_period: [20, 40]}}\n")
    refused = snakemake(root, "-n", "--configfile", "grid.yaml", check=False)
    assert refused.returncode != 0
    line = next(x for x in refused.stderr.splitlines() if x.startswith("config error"))
    assert "needs case n80-conventional" in line and "pdf: never" in line
    assert not (root / "results").exists()
    assert main(["check-config", str(root / "grid.yaml")]) == 2
    root = built_copy(small_builds, tmp_path / "built")
    (root / "grid.yaml").write_text("cases: {grid: {steps_per_period: [20, 40]}}\n" + NO_PDF)
    snakemake(root, "--configfile", "grid.yaml")
    assert (root / "results" / "figures" / "studies" / "errors-n20.png").is_file()


@pytest.mark.pipeline
def test_thirty_extra_cases_build_the_pdf(tmp_path, small_builds):
    root = built_copy(small_builds, tmp_path / "piperobot")
    extra = [
        f"    - {{name: extra_{k:02d}, steps_per_period: {20 + 4 * k}, method: "
        f"{'improved' if k % 2 else 'conventional'}, figures: {str(k < 3).lower()}}}"
        for k in range(30)
    ]
    # and a sweep, whose figure goes to the appendix too (an underscore in its name)
    sweep = "  sweep:\n    - {name: w_scan, model: {omega: [0.5, 2.0]}, steps_per_period: 40}\n"
    (root / "many.yaml").write_text(
        ALWAYS + "cases:\n  extra:\n" + "\n".join(extra) + "\n" + sweep
    )
    snakemake(root, "--configfile", "many.yaml")
    pdf = root / "results" / "paper" / "main.pdf"
    info = subprocess.run(["pdftotext", str(pdf), "-"], capture_output=True, text=True).stdout
    info = " ".join(info.split())
    for k in range(30):
        assert f"extra_{k:02d}" in info  # a table row each, underscores and all
    drawn = [*PAPER_CASES, "extra_00", "extra_01", "extra_02"]
    force = figure_numbers(drawn, STUDY_NAMES)["extra_02/force"]
    assert f"Figure {force}" in info and force == 12 + len(STUDY_NAMES) + 9
    assert "Figures of the further cases" in info
    assert "Figures of the sweeps" in info and "Sweep w_scan (4 cases)" in info


TIMED = (
    "studies:\n  workprecision: {timing: true, repeats: 1, steps_per_period: [20, 40, 80], "
    "rtol: [1.0e-3, 1.0e-4, 1.0e-5], solvers: [RK45, LSODA], batch_cases: 10, "
    "batch_max_steps_per_period: 40}\n"
)


@pytest.mark.pipeline
def test_timing_adds_the_timed_figure_and_the_paper_names_the_cpu(tmp_path, small_builds):
    from piperobot.studies.workprecision import cpu_name

    root = built_copy(small_builds, tmp_path / "piperobot")
    (root / "timed.yaml").write_text(ALWAYS + TIMED)
    # only the study, its figure, the figure list and the paper run again
    assert planned_jobs(root, "--configfile", "timed.yaml") == {
        "all": 1,
        "build_paper": 1,
        # newmark, RK45, LSODA and CVODE's two methods
        "compute_workprecision_part": 5,
        "compute_workprecision": 1,
        "make_tables": 1,
        "plot_workprecision": 1,
    }
    built = snakemake(root, "--configfile", "timed.yaml")
    assert "piperobot: done: results/paper/main.pdf, results/metrics.csv;" in built.stderr
    results = root / "results"
    assert (results / "figures" / "studies" / "workprecision-time.pdf").is_file()
    timings = pd.read_csv(results / "studies" / "workprecision" / "timings.csv")
    assert (timings["cpu"] == cpu_name()).all() and (timings["cpu_seconds"] > 0).any()
    pdf = results / "paper" / "main.pdf"
    text = subprocess.run(["pdftotext", str(pdf), "-"], capture_output=True, text=True).stdout
    text = " ".join(text.split())
    assert f"timed on {' '.join(cpu_name().split())}" in text
    studies = study_figure_names([40, 80], True, timed=True)
    timed = figure_numbers(list(PAPER_CASES), studies)["workprecision-time"]
    assert f"Figure {timed}" in text


@pytest.mark.pipeline
def test_check_config_merges_over_config_yaml_as_snakemake_does(tmp_path, capsys):
    root = checkout(tmp_path / "piperobot")
    config = (root / "config.yaml").read_text()
    (root / "config.yaml").write_text(config.replace("[40, 80]", "[40, 80, 160]"))
    (root / "mine.yaml").write_text(
        NO_PDF + "cases:\n  grid: {method: [improved]}\n  extra:\n"
        "    - {name: stiff, T: 0.05, method: conventional}\n"
    )
    jobs = planned_jobs(root, "--configfile", "mine.yaml")
    cwd = os.getcwd()
    os.chdir(root)
    try:
        assert main(["check-config", "mine.yaml"]) == 0
    finally:
        os.chdir(cwd)
    out = capsys.readouterr().out
    assert "merged over config.yaml" in out
    assert "4 cases: n40-improved, n80-improved, n160-improved, stiff" in out
    assert jobs["simulate_case"] == 4


@pytest.mark.pipeline
@pytest.mark.parametrize(
    "text, expected, by_snakemake",
    [
        ("model: {f: 1.0}\nmodel: {f: 2.0}\n", "model: repeated key", None),
        (
            "simulation: {periods: 10, integrator: newmark}\n",
            "simulation.integrator: removed",
            None,
        ),
        ("cases: {grid: {steps_per_period: [true]}}\n", "steps_per_period[0]", None),
        ("# nothing but a comment\n", "the top level must be a mapping", "keys at top level"),
        ("simulation: {periods: 1e9}\n", "simulation.periods", None),
        (
            "cases: {extra: [{name: run00000000000000000000, steps_per_period: 8, "
            "method: improved}]}\n",
            "periodic wildcard",
            None,
        ),
        # a case named like a paper case is held to what the text says of it
        (
            "cases: {grid: {steps_per_period: [80]}, extra: [{name: n40-conventional, "
            "steps_per_period: 40, method: conventional}, {name: n40-improved, "
            "steps_per_period: 40, method: improved, model: {h1: 5.0, f: 3.0}}]}\n",
            "case n40-improved is one of the paper's four, but its model.f is 3.0",
            None,
        ),
        (
            "cases: {grid: {steps_per_period: [80]}, extra: [{name: n40-conventional, "
            "steps_per_period: 40, method: conventional}, {name: n40-improved, "
            "steps_per_period: 40, method: conventional}]}\n",
            "case n40-improved is one of the paper's four, but its method is conventional",
            None,
        ),
    ],
)
def test_check_config_and_snakemake_refuse_alike(tmp_path, capsys, text, expected, by_snakemake):
    root = checkout(tmp_path / "piperobot")
    (root / "bad.yaml").write_text(text)
    result = snakemake(root, "-n", "--configfile", "bad.yaml", check=False)
    assert result.returncode != 0
    output = result.stdout + result.stderr
    assert (by_snakemake or expected) in output, output
    assert "Traceback" not in output
    cwd = os.getcwd()
    os.chdir(root)
    try:
        assert main(["check-config", "bad.yaml"]) == 2
    finally:
        os.chdir(cwd)
    err = capsys.readouterr().err
    assert expected in err and len(err.strip().splitlines()) == 1


@pytest.mark.pipeline
@pytest.mark.parametrize(
    "target, expected",
    [
        (
            "results/studies/design/chunks/99.parquet",
            "no design chunk 99: this config makes design chunks 0-1",
        ),
        ("results/figures/studies/errors-n999.pdf", "no step 999 in cases.grid"),
        ("./results/simulations/zzz.parquet", "no case zzz in this config"),
        ("results/metrics/zzz.json", "no case zzz in this config"),
        ("results/figures/quiet/phase.png", "case quiet draws no figures (figures: false)"),
        ("simulate_chunk_1", "no simulate chunk 1: this config makes simulate chunk 0 only"),
        # without the PDF the paper cases are not checked, so no PDF by name either
        ("results/paper/main.pdf", "this run builds no PDF: paper.pdf is never"),
    ],
)
def test_a_target_outside_the_plan_is_refused_before_any_job(tmp_path, target, expected):
    root = checkout(tmp_path / "piperobot")
    (root / "mine.yaml").write_text(
        NO_PDF + "cases: {extra: [{name: quiet, steps_per_period: 30, method: improved, "
        "figures: false}]}\nstudies: {design: {chunk_size: 800}}\n"
    )
    # the target before --configfile, which takes every word after it
    result = snakemake(root, target, "--configfile", "mine.yaml", check=False)
    assert result.returncode == 1
    last = result.stderr.strip().splitlines()[-1]
    assert last.startswith(f"piperobot: {expected}"), result.stderr
    assert not (root / "results").exists()


@pytest.mark.pipeline
def test_lint_leaves_only_the_documented_warnings(small_builds):
    out = snakemake(small_builds[0], "--lint", check=False)
    warnings = {
        line.strip().split(" in line ")[0]
        for line in (out.stdout + out.stderr).splitlines()
        if line.strip().startswith("* ")
    }
    # both explained in docs/development.md
    assert warnings == {
        "* Specify a conda environment or container for each rule.:",
        "* Environment variable PYTHONPATH used but not asserted with envvars directive",
    }


@pytest.mark.pipeline
def test_html_report_holds_every_figure_with_its_label(small_builds):
    root = small_builds[1]
    snakemake(root, "--configfile", "always.yaml", "--report", "results/report.html")
    html = (root / "results" / "report.html").read_text()
    for n in range(1, 13 + len(STUDY_NAMES)):  # the cases' and the studies' figures
        assert f"Fig. {n}" in html
    for caption in (
        "Time histories of one case",
        "Phase-plane curves of one case",
        "Friction force P = f sin(wt) - a",
        "Convergence study",
        "Step sensitivity: the ratio",
        "Work-precision: the largest displacement error",
        "Design map, the sawtooth",
    ):
        assert caption in html
    # a case's figure is named by what it shows, its caption gives the case's parameters
    assert "Fig. 2, phase planes" in html and "Fig. 12, friction force" in html
    assert "v0 = 0; T = 0.15708 (40 steps per period); improved method; 10 periods" in html
    # the metrics are a table in the page as well as a download
    assert "tables/metrics.html" in html and "Metrics of the cases" in html


def _without_tex(root: Path, *args: str) -> subprocess.CompletedProcess:
    """A dry run with a PATH that holds Python, snakemake and `which`, but no latexmk.

    (The Slurm executor plugin, when installed, runs `which` as it loads.)
    """
    tools = root.parent / "tools"
    if not tools.exists():
        tools.mkdir()
        (tools / "which").symlink_to(shutil.which("which"))
    path = os.pathsep.join([str(Path(sys.executable).parent), str(tools)])
    env = dict(os.environ, PATH=path)
    assert shutil.which("latexmk", path=path) is None
    return subprocess.run(
        [*SNAKEMAKE, "-n", "--quiet", "rules", *args],
        cwd=root,
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
    )


@pytest.mark.pipeline
def test_pdf_modes_without_tex(tmp_path):
    root = checkout(tmp_path / "piperobot")
    auto = _without_tex(root)
    assert auto.returncode == 0
    notes = [line for line in auto.stderr.splitlines() if line.startswith("paper.pdf:")]
    assert len(notes) == 1 and "apt-get install latexmk" in notes[0]
    assert "build_paper" not in auto.stdout and "make_tables" in auto.stdout
    (root / "always.yaml").write_text(ALWAYS)
    always = _without_tex(root, "--configfile", "always.yaml")
    assert always.returncode != 0
    assert "paper.pdf is 'always' but latexmk is not installed" in always.stderr


@pytest.mark.pipeline
def test_numbers_in_exponent_form_are_numbers_for_snakemake_too(tmp_path):
    # YAML 1.1, which Snakemake's own loader follows, reads 5e-2 as a string;
    # the strict re-read takes the files' values as YAML 1.2 numbers
    root = checkout(tmp_path / "piperobot")
    (root / "mine.yaml").write_text(NO_PDF + "model: {h2: 5e-2, f: 1E0}\n")
    assert planned_jobs(root, "--configfile", "mine.yaml")["simulate_case"] == 4
    assert main(["check-config", str(root / "mine.yaml")]) == 0


def test_the_snakefile_asks_for_the_snakemake_pyproject_asks_for():
    # the mistake caught: raising the floor in one place only, so that an
    # older Snakemake either fails deep in a build or is refused needlessly
    import tomllib

    floor = re.search(r'^min_version\("([\d.]+)"\)$', (REPO / "Snakefile").read_text(), re.M)
    pyproject = tomllib.loads((REPO / "pyproject.toml").read_text())
    pipeline = pyproject["project"]["optional-dependencies"]["pipeline"]
    (spec,) = [s for s in pipeline if s.startswith("snakemake")]
    assert floor and f">={floor[1].removesuffix('.0')}," in spec.replace(" ", "") + ",", spec
