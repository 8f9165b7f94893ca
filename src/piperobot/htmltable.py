"""Tables as HTML pages, for the report to show in its page (a CSV is only a download there)."""

from __future__ import annotations

import html

import pandas as pd

#: The page's look: compact, numbers right-aligned, the header kept in view.
STYLE = (
    "body{font-family:sans-serif;font-size:12px;margin:8px}"
    "table{border-collapse:collapse}"
    "th,td{padding:2px 6px;border-bottom:1px solid #ddd;white-space:nowrap}"
    "th{position:sticky;top:0;background:#f4f4f4;text-align:left}"
    "td.n{text-align:right;font-variant-numeric:tabular-nums}"
)


def _cell(value: object) -> str:
    if value is None or (isinstance(value, float) and value != value) or value is pd.NA:
        return "<td></td>"
    if isinstance(value, float):
        return f'<td class="n">{value:.6g}</td>'
    if isinstance(value, int) and not isinstance(value, bool):
        return f'<td class="n">{value}</td>'
    return f"<td>{html.escape(str(value))}</td>"


def html_table(frame: pd.DataFrame, title: str) -> str:
    """Write ``frame`` as a whole HTML page: a heading, then one row per row of the frame.

    Floats take 6 significant digits (the CSV beside it keeps every
    digit); a missing value is an empty cell. The page is the same for the
    same frame, byte for byte.
    """
    head = "".join(f"<th>{html.escape(str(c))}</th>" for c in frame.columns)
    rows = "\n".join(
        "<tr>" + "".join(_cell(v) for v in row) + "</tr>"
        for row in frame.astype(object).itertuples(index=False)
    )
    return (
        '<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8">'
        f"<title>{html.escape(title)}</title><style>{STYLE}</style></head><body>\n"
        f"<h3>{html.escape(title)}</h3>\n<table><thead><tr>{head}</tr></thead><tbody>\n"
        f"{rows}\n</tbody></table>\n</body></html>\n"
    )
