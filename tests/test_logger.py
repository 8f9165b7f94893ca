"""The console logger (snakemake_logger_plugin_piperobot): a line as a job starts and ends."""

import logging
from types import SimpleNamespace

import pytest
from snakemake_interface_logger_plugins.common import LogEvent
from snakemake_interface_logger_plugins.registry import LoggerPluginRegistry

from snakemake_logger_plugin_piperobot import LogHandler


def _record(message=None, level=logging.INFO, **fields):
    record = logging.LogRecord("snakemake", level, __file__, 0, message, None, None)
    record.__dict__.update(fields)
    return record


@pytest.fixture
def handler():
    made = LogHandler(SimpleNamespace(dryrun=False, stdout=False), None)
    made.setFormatter(logging.Formatter("%(message)s"))
    return made


def _said(capsys) -> list[str]:
    return capsys.readouterr().err.splitlines()


def test_snakemake_finds_the_plugin_by_its_name():
    assert LoggerPluginRegistry().get_plugin("piperobot").log_handler is LogHandler


def test_a_job_is_a_line_as_it_starts_and_one_as_it_ends(handler, capsys):
    handler.emit(_record("Job stats: ...", event=LogEvent.RUN_INFO, stats={"total": 3}))
    start = dict(event=LogEvent.JOB_INFO, rule_name="simulate_case")
    handler.emit(_record(**start, jobid=4, wildcards={"case": "n40-improved"}))
    handler.emit(_record(**start, jobid=5, wildcards={"case": "n80-improved"}))
    handler.emit(_record("Select jobs to execute..."))
    handler.emit(_record("Execute 2 jobs..."))
    handler.emit(_record("Finished jobid: 4", event=LogEvent.JOB_FINISHED, job_id=4))
    handler.emit(_record(event=LogEvent.PROGRESS, done=1, total=3))
    assert _said(capsys) == [
        "Job stats: ...",
        "started  simulate_case n40-improved (1 running, 0 of 3 done)",
        "started  simulate_case n80-improved (2 running, 0 of 3 done)",
        "finished simulate_case n40-improved: 1 of 3 steps (33%) done",
    ]


def test_a_failed_job_is_one_line_naming_its_log(handler, capsys):
    handler.emit(_record(event=LogEvent.JOB_INFO, jobid=7, rule_name="make_tables", wildcards={}))
    error = dict(event=LogEvent.JOB_ERROR, jobid=7, rule_name="make_tables")
    handler.emit(_record("Error in rule make_tables", logging.ERROR, **error, log=["r/x.log"]))
    assert _said(capsys)[-1] == "failed   make_tables; its log: r/x.log"


def test_other_records_pass_as_snakemake_writes_them_but_the_closing_lines(handler, capsys):
    for message in ("Nothing to be done.", "Complete log(s): /x/.snakemake/log/a.log"):
        handler.emit(_record(message))
    handler.emit(_record("Elapsed time: 0:00:01"))
    handler.emit(_record("MissingInputException: x", logging.ERROR))
    assert _said(capsys) == ["Nothing to be done.", "MissingInputException: x"]


def test_a_dry_run_lists_the_planned_jobs_one_line_each(capsys):
    # on stdout, as Snakemake writes a dry run
    handler = LogHandler(SimpleNamespace(dryrun=True, stdout=True), None)
    rule = dict(event=LogEvent.JOB_INFO, rule_name="plot_sweep")
    handler.emit(_record(**rule, jobid=2, wildcards={"sweep": "scan", "axis": "omega"}))
    assert capsys.readouterr().out.splitlines() == ["planned  plot_sweep scan omega"]
