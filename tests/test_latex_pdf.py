"""The paper's PDF, built with latexmk (latex/pdf)."""

import logging

import pytest

from piperobot.latex.pdf import BUILD_FOLDER, build_pdf, fresh_folder

TINY_PAPER = r"""\documentclass{article}
\begin{document}
A page.
\end{document}
"""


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
