"""What every pipeline job does around its work (jobs)."""

import subprocess
import sys

import pytest

from piperobot.jobs import job_log

TINY_PAPER = r"""\documentclass{article}
\begin{document}
A page.
\end{document}
"""


def test_a_log_that_cannot_be_opened_is_one_line(tmp_path):
    (tmp_path / "file").write_text("")
    code = (
        "from piperobot.jobs import job_log\n"
        f"with job_log({str(tmp_path / 'file' / 'job.log')!r}, 'simulate_case n40'):\n"
        "    pass\n"
    )
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert result.returncode == 1
    (line,) = result.stderr.strip().splitlines()
    assert line.startswith("simulate_case n40 failed: cannot write its log")


def test_a_failing_block_logs_its_traceback_and_prints_one_line(tmp_path, capsys):
    log = tmp_path / "logs" / "job.log"
    with pytest.raises(SystemExit) as stop, job_log(log, "make_tables"):
        raise ValueError("a metrics file is wrong")
    assert stop.value.code == 1
    (line,) = capsys.readouterr().err.strip().splitlines()
    assert line == f"make_tables failed: a metrics file is wrong (traceback in {log})"
    assert "Traceback" in log.read_text() and "ValueError" in log.read_text()
