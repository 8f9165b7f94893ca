r"""LaTeX building blocks: numbers, escaped text, macro files and long tables.

Every number in the paper comes from a macros file, which defines
``\pr{<key>}{<name>}``; an unknown key stops the LaTeX run with an error
instead of printing nothing.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

from piperobot.config import Case


def latex_escape(text: str) -> str:
    r"""Escape the characters a case id or a path may hold (``_`` to ``\_``, ...)."""
    for char, escaped in (
        ("\\", r"\textbackslash{}"),
        ("_", r"\_"),
        ("&", r"\&"),
        ("%", r"\%"),
        ("#", r"\#"),
        ("$", r"\$"),
        ("{", r"\{"),
        ("}", r"\}"),
        ("~", r"\textasciitilde{}"),
        ("^", r"\textasciicircum{}"),
    ):
        if char == "\\":
            text = text.replace(char, "\0")
        else:
            text = text.replace(char, escaped)
    return text.replace("\0", r"\textbackslash{}")


def case_tex(case_id: str) -> str:
    r"""Write a case id as LaTeX: ``\texttt{n40\_x}``."""
    return rf"\texttt{{{latex_escape(case_id)}}}"


def format_number(value: float | int | None, kind: str = "num", digits: int = 6) -> str:
    r"""Format a number for LaTeX text.

    ``int`` as is; ``num`` with ``digits`` significant digits (6 unless
    given, trailing zeros dropped), ``sig`` with ``digits`` and ``num3`` with
    3 significant digits, trailing zeros kept;
    ``sci`` with 3 significant digits, as ``1.23\times10^{-4}`` in math mode
    outside [0.01, 1000). A ``num`` or ``num3`` value that Python would write
    with an exponent, or one that rounds to 1000, takes the ``sci`` form.
    A missing value (None or NaN) prints as an em dash, an infinity as
    ``\infty``.
    """
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return "---"
    if math.isinf(value):
        return r"\ensuremath{\infty}" if value > 0 else r"\ensuremath{-\infty}"
    if kind == "int":
        return str(int(value))
    if kind == "sci" and value == 0:
        return "0"
    if kind == "sci" and 1e-2 <= abs(value) < 1e3:
        kind = "num3"
    if kind == "sci":
        return _scientific(f"{value:.2e}")
    if kind == "num":
        text = f"{value:.{digits}g}"
    else:  # '#' keeps the trailing zeros: three digits are three digits
        text = f"{value:#.{3 if kind == 'num3' else digits}g}".rstrip(".")
    if "e" in text:
        return _scientific(text)
    return rf"\ensuremath{{{text}}}" if value < 0 else text


def _scientific(text: str) -> str:
    r"""Write Python's ``1.23e-04`` as ``1.23\times10^{-4}`` in math mode, digits kept."""
    mantissa, exponent = text.split("e")
    return rf"\ensuremath{{{mantissa}\times10^{{{int(exponent)}}}}}"


def step_label(case: Case) -> str:
    r"""``$2\pi/40$`` or ``$0.05$``: the time step T of a case.

    ``steps_per_period`` N gives T = 2 pi / (N omega), written with both
    numbers where omega is not 1 (``$2\pi/(40\,\omega)$, $\omega = 3$`` would
    hide N; ``$2\pi/(40 \times 3)$`` shows it), so that a reader sees the
    steps per period: ``$2\pi/40$`` at omega = 1.
    """
    if case.steps_per_period is not None:
        omega = case.model.omega
        if omega == 1.0:
            return rf"$2\pi/{case.steps_per_period}$"
        return rf"$2\pi/({case.steps_per_period} \times {omega:.6g})$"
    return rf"${case.T:g}$"


def longtable(columns: str, caption: str, label: str, head: list[str], rows: list[str]) -> str:
    """Build a booktabs ``longtable`` that repeats its header on every page."""
    lines = [
        rf"\begin{{longtable}}{{@{{}}{columns}@{{}}}}",
        rf"\caption{{{caption}}}\label{{{label}}}\\",
        r"\toprule",
        *head,
        r"\midrule",
        r"\endfirsthead",
        r"\caption[]{(continued)}\\",  # the same number on each page it runs onto
        r"\toprule",
        *head,
        r"\midrule",
        r"\endhead",
        r"\bottomrule",
        r"\endfoot",
        *rows,
        r"\end{longtable}",
        "",
    ]
    return "\n".join(lines)


def macros_tex(values: Mapping[tuple[str, str], str], comment: str) -> str:
    r"""Define ``\pr{key}{name}`` for each ``(key, name) -> text`` of ``values``."""
    lines = [f"% {comment}; written by piperobot, do not edit.", r"\makeatletter"]
    lines += [rf"\@namedef{{pr@{key}@{name}}}{{{text}}}" for (key, name), text in values.items()]
    lines += [
        r"\makeatother",
        r"\providecommand{\pr}[2]{\ifcsname pr@#1@#2\endcsname\csname pr@#1@#2\endcsname"
        r"\else\PackageError{piperobot}{No number #1/#2 in the macros}{}\fi}",
        "",
    ]
    return "\n".join(lines)
