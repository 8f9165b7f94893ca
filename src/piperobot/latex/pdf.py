"""The paper's PDF: paper/main.tex compiled with latexmk, the same bytes on every build."""

from __future__ import annotations

import logging
from pathlib import Path

#: Scratch folder of the LaTeX build, below the PDF's folder. Snakemake's lock
#: on the working folder means one build at a time, so a leftover is stale.
BUILD_FOLDER = ".build"
#: The line of the paper job's log after which the last LaTeX pass's log follows.
FINAL_LOG_MARK = "--- the last LaTeX pass's log ---"


def fresh_folder(path: Path) -> Path:
    """Make ``path`` an empty folder; a link or file in its place is removed, not followed."""
    import shutil

    if path.is_symlink() or (path.exists() and not path.is_dir()):
        path.unlink()
    shutil.rmtree(path, ignore_errors=True)
    path.mkdir(parents=True)
    return path


def build_pdf(tex: str | Path, results: str | Path, pdf: str | Path, log: logging.Logger) -> None:
    """Compile ``tex`` with latexmk, finding its inputs under ``results``; copy the PDF out.

    The build runs in a scratch folder beside ``pdf`` (removed first, so a
    killed build leaves nothing that lasts), with a fixed date and no file
    paths in the PDF, so that two builds give the same bytes.
    """
    import os
    import shutil
    import subprocess

    tex, pdf = Path(tex).resolve(), Path(pdf)
    build = fresh_folder(pdf.parent / BUILD_FOLDER)
    shutil.copy(tex, build / tex.name)
    env = dict(
        os.environ,
        SOURCE_DATE_EPOCH="0",
        FORCE_SOURCE_DATE="1",
        TEXINPUTS=os.pathsep.join([str(tex.parent), str(Path(results).resolve()), ""]),
    )
    result = subprocess.run(
        ["latexmk", "-pdf", "-interaction=nonstopmode", "-halt-on-error", tex.name],
        cwd=build,
        env=env,
        capture_output=True,
        text=True,
    )
    log.info("%s", result.stdout[-20000:])
    if result.returncode != 0:
        log.error("%s", result.stderr)
        errors = [line for line in result.stdout.splitlines() if line.startswith("!")]
        raise RuntimeError(f"latexmk failed: {errors[0] if errors else 'see the log'}")
    # the last LaTeX pass's own log, where its warnings are final (no reference
    # is undefined on a last pass that left none), for the reader and the tests
    final = (build / f"{tex.stem}.log").read_text(encoding="utf-8", errors="replace")
    log.info("%s\n%s", FINAL_LOG_MARK, final)
    shutil.copy(build / f"{tex.stem}.pdf", pdf)
    shutil.rmtree(build, ignore_errors=True)
