"""What every pipeline job does around its work (jobs)."""

import logging
import subprocess
import sys

import pytest

from piperobot.jobs import BUILD_FOLDER, build_pdf, fresh_folder, job_log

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


@pytest.mark.parametrize("kind", ["file", "link to a folder", "dangling link", "folder"])
def test_the_build_folder_is_made_anew_whatever_stands_in_its_place(tmp_path, kind):
    stale = tmp_path / BUILD_FOLDER
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    (elsewhere / "keep.txt").write_text("not the build's")
    if kind == "file":
        stale.write_text("left by someone")
    elif kind == "link to a folder":
        stale.symlink_to(elsewhere)
    elif kind == "dangling link":
        stale.symlink_to(tmp_path / "missing")
    else:
        stale.mkdir()
        (stale / "main.aux").write_text("left by a killed build")
    assert fresh_folder(stale) == stale
    assert stale.is_dir() and not stale.is_symlink() and list(stale.iterdir()) == []
    assert (elsewhere / "keep.txt").read_text() == "not the build's"  # never followed


def test_a_pdf_builds_in_its_scratch_folder(tmp_path):
    tex = tmp_path / "main.tex"
    tex.write_text(TINY_PAPER)
    pdf = tmp_path / "paper" / "main.pdf"
    pdf.parent.mkdir()
    (pdf.parent / BUILD_FOLDER).write_text("a file in the way")
    build_pdf(tex, tmp_path, pdf, logging.getLogger("test"))
    assert pdf.read_bytes().startswith(b"%PDF")
    assert not (pdf.parent / BUILD_FOLDER).exists()
