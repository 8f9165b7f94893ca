"""Which environment a file was made in: the lock's, or another.

The environment is named by what is installed in it, read with
:mod:`importlib.metadata`: it is ``lock sha256:<first 16 hex digits of the
lock file's digest>`` when every pin of ``requirements/lock.txt`` that
applies to the running Python (its environment markers evaluated here) is
installed at its pinned version, and ``unlocked`` when one is missing or at
another version (:func:`lock_differences` says which). Packages the lock
does not name, and piperobot itself, do not change the name. Parquet
metadata and the PDF carry it, and the pipeline's rules take it as a
parameter, so that a change of environment reruns what it computed.

``scripts/setup.sh`` asks :func:`main` whether the environment is the
lock's, and installs from the lock when it is not.
"""

from __future__ import annotations

import hashlib
import re
import sys
from functools import cache
from importlib import metadata
from pathlib import Path

#: The checkout of this package (an editable install), where the lock lives.
CHECKOUT = Path(__file__).resolve().parents[2]
LOCK = CHECKOUT / "requirements" / "lock.txt"
UNLOCKED = "unlocked"
#: This project's distribution: an editable install, not a pin of the lock.
PROJECT = "piperobot"
# name==version [; marker], once the hashes and comments are taken off
_PIN = re.compile(r"([A-Za-z0-9][A-Za-z0-9._-]*)\s*==\s*([^\s;]+)\s*(?:;(.*))?")


def normalize(name: str) -> str:
    """Return a distribution name as PEP 503 compares it (``PyYAML`` is ``pyyaml``)."""
    return re.sub(r"[-_.]+", "-", name).lower()


@cache
def installed() -> dict[str, str]:
    """Return the distributions this Python imports, read once per process.

    Returns
    -------
    dict of str to str
        Normalized name to version, for the first distribution of each
        name on :data:`sys.path` (the one an import finds).
    """
    found: dict[str, str] = {}
    for dist in metadata.distributions():
        # the two header fields only: dist.metadata parses the whole file, long
        # descriptions included, at ten times the cost (64 ms against 6 here)
        text = dist.read_text("METADATA") or dist.read_text("PKG-INFO") or ""
        fields = {}
        for line in text.partition("\n\n")[0].splitlines():
            key, _, value = line.partition(":")
            if key in ("Name", "Version"):
                fields[key] = value.strip()
        if "Name" in fields and "Version" in fields:
            found.setdefault(normalize(fields["Name"]), fields["Version"])
    return found


def _pins(lock: Path) -> list[tuple[str, str, str | None]]:
    """Read the lock's pins: (normalized name, version, marker or None), in order."""
    text = re.sub(r"\\\n", " ", lock.read_text(encoding="utf-8"))
    pins = []
    for line in text.splitlines():
        # a hash cut short stays in the entry, which is then not a pin
        spec = re.sub(r"\s--hash=sha256:[0-9a-f]{64}(?!\S)", "", f" {line.split('#', 1)[0]}")
        spec = spec.strip()
        if not spec:
            continue
        match = _PIN.fullmatch(spec)
        if match is None:
            raise ValueError(f"not a pin: {spec.split()[0][:60]}")
        name, version, marker = match.groups()
        pins.append((normalize(name), version, marker.strip() if marker else None))
    return pins


@cache
def lock_differences(lock: Path = LOCK) -> dict[str, str]:
    """List the pins of ``lock`` that apply here and are not installed as pinned.

    Parameters
    ----------
    lock : Path
        A hash-pinned requirements file (``requirements/lock.txt``).

    Returns
    -------
    dict of str to str
        Package to what is installed and what the lock says, such as
        ``{"numpy": "2.3.5 (lock 2.4.6)"}`` or ``"not installed (lock 2.4.6)"``;
        empty when the environment holds every applicable pin. A lock that
        cannot be read, or whose markers cannot be parsed, is one entry under
        its file name; a package with two pins that apply here is an entry
        too. Computed once per process and lock: do not modify it.
    """
    try:
        pins = _pins(lock)
    except (OSError, UnicodeDecodeError, ValueError) as error:
        return {lock.name: f"cannot be read ({error})"}
    have = installed()
    try:
        from packaging.markers import InvalidMarker, Marker
        from packaging.version import InvalidVersion, Version
    except ModuleNotFoundError:  # the lock pins packaging: this is not its environment
        pinned = [version for name, version, _ in pins if name == "packaging"]
        return {"packaging": f"not installed (lock {pinned[0] if pinned else '?'})"}
    applying: dict[str, list[str]] = {}
    try:
        for name, version, marker in pins:
            if name != PROJECT and (marker is None or Marker(marker).evaluate()):
                applying.setdefault(name, []).append(version)
    except InvalidMarker as error:
        return {lock.name: f"cannot be read (a marker: {str(error).splitlines()[0][:80]})"}
    differ = {}
    for name, versions in applying.items():
        if len(versions) > 1:
            differ[name] = f"pinned {len(versions)} times for this Python ({', '.join(versions)})"
        elif name not in have:
            differ[name] = f"not installed (lock {versions[0]})"
        else:
            try:
                same = Version(have[name]) == Version(versions[0])
            except InvalidVersion:
                same = have[name] == versions[0]
            if not same:
                differ[name] = f"{have[name]} (lock {versions[0]})"
    return dict(sorted(differ.items()))


@cache
def environment_id(lock: Path = LOCK) -> str:
    """Name the running environment: ``lock sha256:<16 hex>`` or ``unlocked``.

    Parameters
    ----------
    lock : Path
        The lock the environment is compared with.

    Returns
    -------
    str
        The lock's name when :func:`lock_differences` is empty, else ``unlocked``.
    """
    if lock_differences(lock):
        return UNLOCKED
    return f"lock sha256:{hashlib.sha256(lock.read_bytes()).hexdigest()[:16]}"


def main() -> int:
    """Say in one line on stderr how this environment differs from the lock; 0 if it does not.

    ``scripts/setup.sh`` runs it with the environment's Python to decide
    whether to install from the lock.

    Returns
    -------
    int
        The exit status: 0 when the environment is the lock's, 1 otherwise.
    """
    differ = lock_differences()
    if differ:
        listed = ", ".join(f"{name} {text}" for name, text in differ.items())
        print(f"setup: .venv is not the lock's environment: {listed}", file=sys.stderr)
    return 1 if differ else 0


if __name__ == "__main__":
    sys.exit(main())
