"""Snakemake's console output as a line when a job starts and one when it ends.

The workflow profile (``profiles/default/config.yaml``) selects it with
``logger: [piperobot]``. Snakemake's own logger names no job while it runs
and prints five lines or so for each; this one prints, on a terminal and on
a pipe alike, one line as a job starts (what runs, how many run, how many
are done) and one as it ends (with Snakemake's count of steps done). A
failing job's own line, written by the job to stderr, is never redrawn; the
end of a job that failed is one line naming it and its log. Every other
record is written as Snakemake's default logger would (the job table, a
dry run's plan, errors, ``--lint``, ``--report``), but for the scheduler's
"Select jobs to execute..." and "Execute N jobs..." chatter and the two
closing lines (the path of Snakemake's own log and the elapsed time), which
stay in Snakemake's log file: a build ends with piperobot's line naming
the PDF.
"""

from __future__ import annotations

import sys
from logging import LogRecord

from snakemake_interface_logger_plugins.base import LogHandlerBase
from snakemake_interface_logger_plugins.common import LogEvent

#: Scheduler messages that say nothing a start or end line does not.
CHATTER = ("Select jobs to execute...", "Building DAG of jobs...")
#: Closing lines left to Snakemake's log file, so that piperobot's own line
#: (the PDF, the metrics, the report: the Snakefile's onsuccess) ends a build.
CLOSING = ("Complete log(s): ", "Elapsed time: ")


def job_label(rule: str, wildcards: dict | None) -> str:
    """Name a job by its rule and its wildcards' values: ``simulate_case n40-improved``."""
    values = " ".join(str(v) for v in (wildcards or {}).values())
    return f"{rule} {values}" if values else rule


class LogHandler(LogHandlerBase):
    """A start line and an end line a job, on stderr; the rest as Snakemake writes it."""

    def __post_init__(self) -> None:
        self.labels: dict[int, str] = {}
        self.running: set[int] = set()
        self.finished: list[int] = []
        self.done: int | None = None
        self.total: int | None = None

    def _write(self, line: str) -> None:
        # where Snakemake's own stream handler writes: stdout for a dry run, else stderr
        stream = sys.stdout if getattr(self.common_settings, "stdout", False) else sys.stderr
        stream.write(line + "\n")
        stream.flush()

    def _count(self) -> str:
        return "" if self.done is None else f", {self.done} of {self.total} done"

    def emit(self, record: LogRecord) -> None:
        """Write a record: a job's start, end or failure as a line, the rest as Snakemake does."""
        try:
            self._emit(record, record.__dict__)
        except Exception:  # a logger must not stop the build
            self.handleError(record)

    def _emit(self, record: LogRecord, fields: dict) -> None:
        event = fields.get("event")
        if event == LogEvent.JOB_INFO:
            jobid = int(fields["jobid"])
            label = self.labels[jobid] = job_label(fields["rule_name"], fields.get("wildcards"))
            if self.common_settings.dryrun:
                self._write(f"planned  {label}")
                return
            self.running.add(jobid)
            self._write(f"started  {label} ({len(self.running)} running{self._count()})")
        elif event == LogEvent.JOB_FINISHED:
            self.finished.append(int(fields["job_id"]))
        elif event == LogEvent.PROGRESS:
            self.done, self.total = int(fields["done"]), int(fields["total"])
            percent = 100 * self.done // max(self.total, 1)
            for jobid in self.finished:
                self.running.discard(jobid)
                label = self.labels.get(jobid, f"job {jobid}")
                self._write(
                    f"finished {label}: {self.done} of {self.total} steps ({percent}%) done"
                )
            self.finished.clear()
        elif event == LogEvent.JOB_ERROR:
            jobid = int(fields["jobid"])
            self.running.discard(jobid)
            label = self.labels.get(jobid, str(fields.get("rule_name", "")))
            logs = fields.get("log") or []
            where = f"; its log: {', '.join(map(str, logs))}" if logs else ""
            self._write(f"failed   {label}{where}")
        elif event in (LogEvent.GROUP_INFO, LogEvent.GROUP_ERROR, LogEvent.RESOURCES_INFO):
            return
        else:
            if event == LogEvent.RUN_INFO and "total" in (fields.get("stats") or {}):
                # the job table: its total is what the start and end lines count towards
                self.done, self.total = 0, int(fields["stats"]["total"])
            message = record.getMessage() if record.msg is not None else ""
            if (
                message in CHATTER
                or message.startswith(CLOSING)
                or (message.startswith("Execute ") and message.endswith(" jobs..."))
            ):
                return
            if text := self.format(record):
                self._write(text)

    @property
    def writes_to_stream(self) -> bool:
        """Whether it writes to stderr: yes, in place of Snakemake's own stream handler."""
        return True

    @property
    def writes_to_file(self) -> bool:
        """Whether it writes a file: no (Snakemake's own log file is kept)."""
        return False

    @property
    def has_filter(self) -> bool:
        """Whether it filters: no, Snakemake's filter applies the ``quiet`` settings."""
        return False

    @property
    def has_formatter(self) -> bool:
        """Whether it formats: no, the records it passes on take Snakemake's format."""
        return False

    @property
    def needs_rulegraph(self) -> bool:
        """Whether it needs the rule graph: no."""
        return False
