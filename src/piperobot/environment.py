"""Which environment a file was made in: the lock it was installed from, or none.

``scripts/setup.sh`` installs the versions of ``requirements/lock.txt`` and
leaves a stamp in the environment naming what it installed. The id below
is ``lock sha256:<first 16 hex digits of the lock file's digest>`` when the
running environment was installed from this checkout's lock (and its
``pyproject.toml``), and ``unlocked`` otherwise: set up with
``PIPEROBOT_UNLOCKED=1``, installed by other means, or from an older lock.
Parquet metadata and the PDF carry it, and the pipeline's rules take it as
a parameter, so that a change of environment reruns what it computed.
"""

from __future__ import annotations

import hashlib
import sys
from functools import cache
from pathlib import Path

#: The checkout of this package (an editable install), where the lock lives.
CHECKOUT = Path(__file__).resolve().parents[2]
LOCK = CHECKOUT / "requirements" / "lock.txt"
#: The stamp scripts/setup.sh leaves in the environment it set up.
STAMP = "piperobot-setup"
UNLOCKED = "unlocked"


@cache
def environment_id(prefix: str = sys.prefix) -> str:
    """Name the environment at ``prefix``: the lock it was installed from, or ``unlocked``.

    The stamp of a locked install holds the SHA-256 of the lock followed by
    ``pyproject.toml``, as ``sha256sum`` gives it; it must match this
    checkout's files.
    """
    try:
        stamp = (Path(prefix) / STAMP).read_text(encoding="utf-8").split()
        lock = LOCK.read_bytes()
        project = (CHECKOUT / "pyproject.toml").read_bytes()
    except OSError:
        return UNLOCKED
    installed = hashlib.sha256(lock + project).hexdigest()
    if stamp != ["locked", installed]:
        return UNLOCKED
    return f"lock sha256:{hashlib.sha256(lock).hexdigest()[:16]}"
