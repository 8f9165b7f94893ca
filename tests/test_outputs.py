"""What the pipeline writes, and where (outputs)."""

from piperobot.config import PAPER_CASES
from piperobot.outputs import (
    FIGURE_KINDS,
    STUDY_FIGURES,
    case_figure,
    figure_numbers,
    list_stale_files,
    log,
    stale_files,
    study_figure_names,
    study_outputs,
    under,
)


def test_study_figures_follow_the_grid_in_the_papers_order():
    studies = ["sensitivity", "convergence", "workprecision"]
    design = ["design-velocity", "design-errors", "design-sawtooth"]
    assert study_figure_names([40, 80], True) == [
        "force-residuals",
        "errors-n40",
        "errors-n80",
        *studies,
        *design,
    ]
    assert study_figure_names([], False) == [*studies, *design]
    timed = study_figure_names([], False, timed=True)
    assert timed == [*studies, "workprecision-time", *design]
    assert len({f.name for f in STUDY_FIGURES}) == len(STUDY_FIGURES)


def test_paths_are_relative_to_the_output_folder_the_rules_place_them_in():
    # the LaTeX finds a figure by this path, whatever the output folder
    assert case_figure("force", "pdf", "n40-improved") == "figures/n40-improved/force.pdf"
    assert under("results-mine", "metrics.csv") == "results-mine/metrics.csv"
    assert under("r", {"a": "x.csv"}) == {"a": "r/x.csv"}
    assert under("r", ["x", "y/z"]) == ["r/x", "r/y/z"]


def test_files_the_config_no_longer_makes_are_listed_not_deleted(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    for name in [
        "metrics.csv",
        "metrics/a.json",
        "metrics/gone.json",
        "logs/x.log",
        "report.html",
    ]:
        (tmp_path / "out" / name).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / "out" / name).write_text("")
    made = {"out/metrics.csv", "out/metrics/./a.json", "out/logs/x.log"}
    assert stale_files("out", made) == ["out/metrics/gone.json"]
    line = list_stale_files("out", made)
    assert "1 file under out/" in line and "xargs rm -- < out/logs/stale-files.txt" in line
    assert (tmp_path / "out/logs/stale-files.txt").read_text() == "out/metrics/gone.json\n"
    assert (tmp_path / "out/metrics/gone.json").exists()
    # the list is not itself stale; once the file is gone, the list goes too
    assert stale_files("out", made) == ["out/metrics/gone.json"]
    (tmp_path / "out/metrics/gone.json").unlink()
    assert list_stale_files("out", made) == ""
    assert not (tmp_path / "out/logs/stale-files.txt").exists()


def test_figures_are_numbered_in_one_sequence():
    studies = study_figure_names([40, 80], True)
    # an extra case before the paper's in the config, and one after
    numbers = figure_numbers(["n20-improved", *PAPER_CASES, "mine"], studies)
    assert [numbers[f"n40-conventional/{k}"] for k in FIGURE_KINDS] == [1, 2, 3]
    assert numbers["n80-improved/force"] == 12
    assert [numbers[name] for name in studies] == list(range(13, 13 + len(studies)))
    after = 12 + len(studies)
    assert [numbers[f"n20-improved/{k}"] for k in FIGURE_KINDS] == [
        after + 1,
        after + 2,
        after + 3,
    ]
    assert numbers["mine/dynamics"] == after + 4
    assert sorted(numbers.values()) == list(range(1, len(numbers) + 1))


def test_a_log_is_one_per_rule_or_one_per_job_of_a_rule():
    assert log("make_tables") == "logs/make_tables.log"
    assert log("plot_case", "{case}") == "logs/plot_case/{case}.log"


def test_the_timings_are_a_work_precision_output_only_when_timed():
    timed = study_outputs("compute_workprecision", timed=True)
    assert list(timed) == ["timings", "cost", "reach", "search", "startup", "table", "macros"]
    assert list(study_outputs("compute_workprecision", timed=False)) == list(timed)[1:]
    assert study_outputs("gather_design") == {"table": "studies/design/design.parquet"}


def test_an_html_table_shows_every_row_and_escapes_its_text():
    import pandas as pd

    from piperobot.htmltable import html_table

    frame = pd.DataFrame(
        {"case": ["a<b", "c"], "steps_per_period": pd.array([40, None], dtype="Int64")}
    )
    frame["x"] = [0.1234567891, float("nan")]
    page = html_table(frame, "Metrics & more")
    assert "<title>Metrics &amp; more</title>" in page
    assert "<td>a&lt;b</td>" in page and '<td class="n">40</td>' in page
    assert '<td class="n">0.123457</td>' in page
    assert page.count("<tr>") == 3 and page.count("<td></td>") == 2
    assert html_table(frame, "Metrics & more") == page
