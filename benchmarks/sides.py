"""What the benchmarks that compare two commits share: the other commit checked out, medians."""

from __future__ import annotations

import statistics
import subprocess
import tempfile
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from pathlib import Path

HERE = Path(__file__).resolve().parents[1]


@contextmanager
def checked_out(rev: str) -> Iterator[Path]:
    """Check ``rev`` out with ``git worktree add`` into a temporary folder; remove it after."""
    with tempfile.TemporaryDirectory() as scratch:
        folder = Path(scratch) / "base"
        subprocess.run(
            ["git", "-C", str(HERE), "worktree", "add", "--detach", str(folder), rev],
            check=True,
            capture_output=True,
        )
        try:
            yield folder
        finally:
            subprocess.run(
                ["git", "-C", str(HERE), "worktree", "remove", "--force", str(folder)],
                check=False,
                capture_output=True,
            )


def spread(values: Sequence[float], digits: int = 3) -> str:
    """``median [min-max]`` of ``values``, to ``digits`` decimals."""
    low, mid, high = min(values), statistics.median(values), max(values)
    return f"{mid:.{digits}f} [{low:.{digits}f}-{high:.{digits}f}]"
