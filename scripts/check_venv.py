"""Check that this Python's environment holds exactly the lock's versions.

Run it with the environment's own interpreter, so that the lock's markers
are evaluated for it:

    .venv/bin/python scripts/check_venv.py [--lock FILE]

It compares ``pip freeze`` (editable installs aside: that is piperobot
itself) with the pins of the lock whose markers apply here, prints one line
per package that is missing, has another version, or is not in the lock,
and exits 1 if there is any; 0 when they are equal; 2 when the lock cannot
be read.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
from pathlib import Path

from check_lock import LockError, read_lock
from packaging.utils import canonicalize_name
from packaging.version import Version

ROOT = Path(__file__).resolve().parents[1]


def installed() -> dict[str, Version]:
    """Return ``pip freeze``'s packages of this environment, editable ones aside.

    Returns
    -------
    dict of str to Version
        Normalized name to installed version.
    """
    freeze = subprocess.run(
        [
            sys.executable,
            "-m",
            "pip",
            "freeze",
            "--exclude-editable",
            "--disable-pip-version-check",
        ],
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    found: dict[str, Version] = {}
    for line in freeze.splitlines():
        name, sep, version = line.partition("==")
        if sep:
            found[canonicalize_name(name)] = Version(version)
    return found


def differences(lock: Path) -> list[str]:
    """List how this environment differs from the pins of ``lock`` that apply here.

    Parameters
    ----------
    lock : Path
        The hash-pinned lock.

    Returns
    -------
    list of str
        One line per package that differs; empty when they are equal.
    """
    wanted = {
        pin.name: pin.version
        for pin in read_lock(lock)
        if pin.marker is None or pin.marker.evaluate()
    }
    have = installed()
    lines = []
    for name in sorted(wanted.keys() | have.keys()):
        if name not in have:
            lines.append(f"{name}: {wanted[name]} in the lock, not installed")
        elif name not in wanted:
            lines.append(f"{name}: {have[name]} installed, not in the lock")
        elif have[name] != wanted[name]:
            lines.append(f"{name}: {wanted[name]} in the lock, {have[name]} installed")
    return lines


def main(argv: list[str] | None = None) -> int:
    """Run the check; return the exit status (0 equal, 1 different, 2 unreadable)."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--lock", type=Path, default=ROOT / "requirements" / "lock.txt")
    args = parser.parse_args(argv)
    try:
        lines = differences(args.lock)
    except LockError as error:
        print(f"check_venv: {error}", file=sys.stderr)
        return 2
    for line in lines:
        print(f"check_venv: {line}", file=sys.stderr)
    if lines:
        print(
            f"check_venv: {sys.prefix} differs from {args.lock.name} in {len(lines)} packages; "
            "`rm -rf .venv && bash scripts/setup.sh` makes it anew from the lock",
            file=sys.stderr,
        )
        return 1
    print(
        f"check_venv: {sys.prefix} holds exactly the pins of {args.lock.name} that apply here",
        file=sys.stderr,
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
