"""What every pipeline job does around its work: a log that holds everything.

A job's stderr, its warnings and its traceback go to the job's ``log:``
file, so a failure on a cluster node can be read afterwards; the terminal
gets one line naming the job, the error and the log. Third-party libraries
log at WARNING and above only (fontTools, for one, reports every font it
subsets at INFO).
"""

from __future__ import annotations

import logging
import sys
import time
import traceback
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path


@contextmanager
def job_log(path: str | Path, job: str) -> Iterator[logging.Logger]:
    """Send stderr, warnings and logging to ``path`` while the block runs.

    Parameters
    ----------
    path : str or Path
        The job's log file (its folder is created).
    job : str
        What the job is, for the terminal line on failure (e.g.
        ``"simulate_case n40-improved"``).

    Yields
    ------
    logging.Logger
        The ``piperobot`` logger, at INFO level.

    Raises
    ------
    SystemExit
        With status 1 when the block raises: the traceback is in the log.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    terminal = sys.stderr
    with open(path, "w", encoding="utf-8", buffering=1) as log:
        sys.stderr = log
        logging.basicConfig(stream=log, level=logging.WARNING, format="%(message)s", force=True)
        logging.captureWarnings(True)
        logger = logging.getLogger("piperobot")
        logger.setLevel(logging.INFO)
        start = time.perf_counter()
        try:
            yield logger
            logger.info("done in %.2f s", time.perf_counter() - start)
        except BaseException as error:  # Ctrl-C and SystemExit too: the log says why
            traceback.print_exc(file=log)
            summary = " ".join(str(error).split()) or type(error).__name__
            print(f"{job} failed: {summary} (traceback in {path})", file=terminal)
            raise SystemExit(1) from None
        finally:
            logging.shutdown()
            sys.stderr = terminal


class InputError(RuntimeError):
    """An input file of a job that cannot be used; the message says what to do."""


def read_input_samples(path: str | Path):
    """Read a samples file that an earlier job wrote, or say which file to delete.

    Returns
    -------
    tuple
        ``(samples, run)`` as :func:`piperobot.io.read_samples` gives them.

    Raises
    ------
    InputError
        When the file is corrupt: its message names the file and asks for
        it to be deleted, so that the next run simulates it again.
    """
    from piperobot.io import read_samples

    return _read_input(read_samples, path)


def read_input_table(path: str | Path):
    """Read a study table that an earlier job wrote, or say which file to delete."""
    from piperobot.io import read_table

    return _read_input(read_table, path)


def _read_input(read, path: str | Path):
    from piperobot.io import SamplesError

    try:
        return read(path)
    except SamplesError as error:
        raise InputError(
            f"{path} cannot be used ({error}); delete it and run again to recompute it"
        ) from None


#: Scratch folder of the LaTeX build, below the PDF's folder. Snakemake's lock
#: on the working folder means one build at a time, so a leftover is stale.
BUILD_FOLDER = ".build"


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
    build = pdf.parent / BUILD_FOLDER
    shutil.rmtree(build, ignore_errors=True)
    build.mkdir(parents=True)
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
    shutil.copy(build / f"{tex.stem}.pdf", pdf)
    shutil.rmtree(build, ignore_errors=True)
