"""Comparing a metrics table with a committed baseline (``piperobot compare-metrics``).

Both tables are read as text first, with the standard library's CSV reader,
so that nothing is guessed: case ids stay text (``007`` is not ``7``, ``NA``
is not missing), a column named twice is refused, and only the metric
columns are read as numbers. An empty cell is a missing value; ``nan``,
``inf`` and ``-inf`` are read as written.
"""

from __future__ import annotations

import csv
import io
import math
from pathlib import Path

import pandas as pd

from piperobot.config_errors import short_repr
from piperobot.metrics import METRIC_NAMES, PARAMETER_COLUMNS

#: Columns of a metrics table that hold numbers; every other column is text.
NUMERIC_COLUMNS = (*METRIC_NAMES, *(c for c in PARAMETER_COLUMNS if c != "method"))
#: Columns that say what a case is, not what it scored: not compared, so that a
#: baseline written before a table carried them compares the same.
NOT_COMPARED = PARAMETER_COLUMNS
#: Columns of the report of :func:`compare_metrics`.
MOVED_COLUMNS = ["case", "metric", "baseline", "new", "difference"]

Cell = float | str | None


class TableError(ValueError):
    """A metrics table that cannot be compared; the message is one line."""


def read_metrics_table(path: str | Path) -> dict[str, dict[str, Cell]]:
    """Read a metrics CSV into ``{case: {column: value}}``, in file order.

    Raises
    ------
    TableError
        For a missing, empty or non-UTF-8 file, a header without ``case`` or
        with a column named twice, a row of the wrong length, a case listed
        twice, or a metric cell that is not a number.
    """
    try:
        text = Path(path).read_bytes().decode("utf-8")
    except FileNotFoundError:
        raise TableError(f"{path}: no such file") from None
    except IsADirectoryError:
        raise TableError(f"{path}: is a folder") from None
    except UnicodeDecodeError:
        raise TableError(f"{path}: not UTF-8 text") from None
    except OSError as error:
        raise TableError(f"cannot read {path}: {error.strerror or error}") from None
    try:
        rows = list(csv.reader(io.StringIO(text, newline="")))
    except csv.Error as error:
        raise TableError(f"cannot read {path}: {error}") from None
    if not rows:
        raise TableError(f"{path}: empty")
    header, body = rows[0], rows[1:]
    if "case" not in header:
        raise TableError(f"{path} has no 'case' column")
    repeated = sorted({name for name in header if header.count(name) > 1})
    if repeated:
        raise TableError(f"{path}: column {repeated[0]!r} appears more than once")
    table: dict[str, dict[str, Cell]] = {}
    for number, row in enumerate(body, start=2):
        if len(row) != len(header):
            raise TableError(
                f"{path}: line {number} has {len(row)} fields; the header has {len(header)}"
            )
        cells = dict(zip(header, row, strict=True))
        case = cells.pop("case")
        if case in table:
            raise TableError(f"{path}: case {case!r} appears more than once")
        table[case] = {name: _cell(path, case, name, text) for name, text in cells.items()}
    return table


def _cell(path: str | Path, case: str, name: str, text: str) -> Cell:
    if name not in NUMERIC_COLUMNS:
        return text
    if text == "":
        return None
    try:
        return float(text)
    except ValueError:
        raise TableError(
            f"{path}: {name} of case {case!r} is not a number (got {short_repr(text)})"
        ) from None


def compare_metrics(
    new: dict[str, dict[str, Cell]],
    baseline: dict[str, dict[str, Cell]],
    rtol: float = 1e-9,
    atol: float = 1e-12,
) -> pd.DataFrame:
    """List every value that moved beyond ``atol + rtol * |baseline|``.

    Parameters
    ----------
    new, baseline : dict
        Tables as :func:`read_metrics_table` gives them.
    rtol, atol : float
        Relative and absolute tolerance for finite numbers. A missing value
        equals a missing one, NaN equals NaN and an infinity the same
        infinity; any other change from or to a non-finite value has moved.
        Text must match exactly. The columns of :data:`NOT_COMPARED` (the
        case's parameters) are left out: only metric columns are compared.

    Returns
    -------
    pandas.DataFrame
        Columns ``case, metric, baseline, new, difference``, one row per moved
        value; a case or column present in only one table is a row too, with
        None on the missing side.
    """
    cases = list(dict.fromkeys([*baseline, *new]))
    names = list(
        dict.fromkeys(
            name
            for table in (baseline, new)
            for row in table.values()
            for name in row
            if name not in NOT_COMPARED
        )
    )
    moved = []
    for case in cases:
        for name in names:
            old = baseline.get(case, {}).get(name, _ABSENT)
            cur = new.get(case, {}).get(name, _ABSENT)
            if _moved(old, cur, rtol, atol):
                shown_old, shown_new = (None if v is _ABSENT else v for v in (old, cur))
                difference = (
                    cur - old if isinstance(old, float) and isinstance(cur, float) else math.nan
                )
                moved.append((case, name, shown_old, shown_new, difference))
    return pd.DataFrame(moved, columns=MOVED_COLUMNS)


_ABSENT = object()  # a case or column that one table lacks


def _moved(old: object, new: object, rtol: float, atol: float) -> bool:
    if old is _ABSENT or new is _ABSENT:
        return True
    if not (isinstance(old, float) and isinstance(new, float)):
        return old != new  # text, or a missing value against anything
    if math.isfinite(old) and math.isfinite(new):
        return not abs(new - old) <= atol + rtol * abs(old)
    if math.isnan(old) and math.isnan(new):
        return False
    return old != new  # equal infinities are equal; all else moved
