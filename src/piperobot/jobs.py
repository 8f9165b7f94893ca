"""What every pipeline job does around its work: a log that holds everything, checked inputs.

A job's stderr, its warnings and its traceback go to the job's ``log:``
file, so a failure on a cluster node can be read afterwards; the terminal
gets one line naming the job, the error and the log. Third-party libraries
log at WARNING and above only (fontTools, for one, reports every font it
subsets at INFO). The files earlier jobs wrote are read through
``read_input_*``, which refuse another case's or study's file, or a corrupt
one, with an :class:`InputError` that says to delete it.
"""

from __future__ import annotations

import json
import logging
import sys
import time
import traceback
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import TYPE_CHECKING, NoReturn

if TYPE_CHECKING:
    import pandas as pd

    from piperobot.config import Case, ExactRun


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
    terminal = sys.stderr
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        opened = open(path, "w", encoding="utf-8", buffering=1)  # noqa: SIM115
    except OSError as error:  # a full disk, a read-only folder
        print(f"{job} failed: cannot write its log {path}: {error.strerror}", file=terminal)
        raise SystemExit(1) from None
    with opened as log:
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


def read_input_samples(path: str | Path, expected: Case) -> pd.DataFrame:
    """Read the samples file of ``expected`` that an earlier job wrote, or say what to do.

    The file records the case it was computed for; it is refused unless
    that record is ``expected`` in every field (model, step, duration,
    method), so a file of another case, or the exact solution, copied into
    its place never reaches the tables.

    Raises
    ------
    InputError
        When the file is corrupt or another case's: its message names the
        file and asks for it to be deleted, so that the next run simulates
        it again.
    """
    from piperobot.io import read_samples

    samples, run = _read_input(read_samples, path)
    if run != expected:
        _refuse(path, f"it was computed for {_difference(run, expected)}")
    return samples


def read_input_table(path: str | Path, description: str) -> pd.DataFrame:
    """Read a study table that an earlier job wrote for ``description``, or say what to do."""
    from piperobot.io import read_table

    frame, written_for = _read_input(read_table, path)
    if _canonical(written_for) != _canonical(description):
        _refuse(path, "it was computed for another study or chunk")
    return frame


def read_input_metrics(path: str | Path, case: Case | None = None) -> dict:
    """Read a metrics file that an earlier job wrote, checked against :class:`CaseMetrics`.

    The case's parameters a file carries before its metrics
    (:data:`piperobot.metrics.PARAMETER_COLUMNS`) must be those of ``case``
    when it is given; the metrics are returned without them.

    Raises
    ------
    InputError
        Naming the file and what is wrong: not UTF-8 JSON, a key given twice,
        an unknown or missing metric, a value of the wrong type or sign, the
        parameters of another case.
    """
    from pydantic import ValidationError

    from piperobot.config_errors import format_validation_error
    from piperobot.metrics import PARAMETER_COLUMNS, CaseMetrics, case_parameters

    try:
        values = json.loads(Path(path).read_text(encoding="utf-8"), object_pairs_hook=_unique)
    except (OSError, UnicodeDecodeError, ValueError) as error:
        _refuse(path, f"not a metrics file: {' '.join(str(error).split())[:120]}")
    if isinstance(values, dict):
        given = {k: values.pop(k) for k in PARAMETER_COLUMNS if k in values}
        if case is not None and given:
            expected = case_parameters(case)
            wrong = [k for k, v in given.items() if v != expected[k]]
            if wrong:
                k = wrong[0]
                _refuse(
                    path,
                    f"it was computed for another case: {k} {given[k]!r} (this case: "
                    f"{expected[k]!r})",
                )
    try:
        return CaseMetrics.model_validate(values).model_dump()
    except ValidationError as error:
        _refuse(path, format_validation_error(error, CaseMetrics).splitlines()[0])


def input_error(path: str | Path, problem: str) -> InputError:
    """Make the error of an input file that cannot be used: it names the file and the way out."""
    return InputError(
        f"{path} cannot be used ({problem}); delete it and run again to recompute it"
    )


def _refuse(path: str | Path, problem: str) -> NoReturn:
    raise input_error(path, problem) from None


def _read_input(read, path: str | Path):
    from piperobot.io import ParquetError

    try:
        return read(path)
    except ParquetError as error:
        _refuse(path, str(error))


def _unique(pairs: list[tuple[str, object]]) -> dict:
    keys = [key for key, _ in pairs]
    if repeated := sorted({key for key in keys if keys.count(key) > 1}):
        raise ValueError(f"key {repeated[0]!r} appears more than once")
    return dict(pairs)


def _canonical(text: str) -> object:
    try:
        return json.loads(text)
    except ValueError:
        return text


def _difference(run: Case | ExactRun, expected: Case) -> str:
    """Say how the case a file was computed for differs from ``expected``, in a few words."""
    if not isinstance(run, type(expected)):
        return "the exact solution (piperobot exact), not a simulation"
    found, wanted = _flat(run.model_dump()), _flat(expected.model_dump())
    differing = [k for k in wanted if found.get(k) != wanted[k]]
    shown = ", ".join(f"{k} {found.get(k)!r} (this case: {wanted[k]!r})" for k in differing[:3])
    return "another case: " + shown + (", ..." if len(differing) > 3 else "")


def _flat(values: dict, prefix: str = "") -> dict:
    flat: dict[str, object] = {}
    for key, value in values.items():
        if isinstance(value, dict):
            flat |= _flat(value, f"{prefix}{key}.")
        else:
            flat[f"{prefix}{key}"] = value
    return flat
