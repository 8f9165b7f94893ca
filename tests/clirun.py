"""The command line run in the tests' own process, as a child would run it."""

import contextlib
import io
import warnings
from contextlib import redirect_stderr, redirect_stdout
from dataclasses import dataclass
from pathlib import Path

from piperobot.cli import main


@dataclass
class Ran:
    """What a command did: its exit status and what it printed."""

    returncode: int
    stdout: str = ""
    stderr: str = ""


def run_cli(*args: str, cwd: Path | None = None) -> Ran:
    """Run the command line in this process, in ``cwd``, capturing what it prints.

    A child costs a second of imports per call; the parsing and the refusals
    are the same in-process. Only what the process itself does (signals,
    closed pipes, start-up, work that must be refused under a memory limit)
    needs one.
    """
    out, err = io.StringIO(), io.StringIO()
    with (
        contextlib.chdir(cwd or Path.cwd()),
        redirect_stdout(out),
        redirect_stderr(err),
        warnings.catch_warnings(record=True) as caught,
    ):
        warnings.simplefilter("always")
        status = main(list(args))
    # the warnings a child would print: Python's default filters hide these
    hidden = (DeprecationWarning, PendingDeprecationWarning, ImportWarning, ResourceWarning)
    shown = [w for w in caught if not issubclass(w.category, hidden)]
    printed = "".join(
        warnings.formatwarning(w.message, w.category, w.filename, w.lineno) for w in shown
    )
    return Ran(status, out.getvalue(), err.getvalue() + printed)
