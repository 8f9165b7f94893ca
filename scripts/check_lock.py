"""Check, offline, that the lock still satisfies pyproject.toml.

Every requirement of ``pyproject.toml`` (the base dependencies and those of
each optional extra) must have, in every environment the lock is made for
(Linux on x86_64 and aarch64, Python 3.11 to 3.13), exactly one pin of the
lock whose marker applies there, and that pin's version must meet the
requirement's specifier. Every pin must be exact (``==``) and carry a hash.

Nothing is fetched: the answer depends on the two files only, so a new
upstream release never changes it. On failure it prints one line naming each
unmet requirement and the command that refreshes the lock, and exits 1; a
file it cannot read is exit 2.

    python scripts/check_lock.py [--pyproject FILE] [--lock FILE]
"""

from __future__ import annotations

import argparse
import re
import sys
import tomllib
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

try:
    from packaging.markers import Marker
    from packaging.requirements import InvalidRequirement, Requirement
    from packaging.utils import canonicalize_name
    from packaging.version import Version
except ModuleNotFoundError:  # the OS python3, say: exit 2 (cannot check), not 1 (unmet)
    print(
        f"{Path(sys.argv[0]).stem}: {sys.executable} has no packaging; "
        "run it with .venv/bin/python (bash scripts/setup.sh makes it)",
        file=sys.stderr,
    )
    sys.exit(2)

ROOT = Path(__file__).resolve().parents[1]
REFRESH = "bash scripts/lock.sh"
PYTHONS = ("3.11", "3.12", "3.13")
MACHINES = ("x86_64", "aarch64")
HASH = re.compile(r"\s--hash=sha256:[0-9a-f]{64}\b")


class LockError(Exception):
    """A file that cannot be read as a pyproject or a lock."""


@dataclass(frozen=True)
class Pin:
    """One entry of the lock: ``name==version``, where ``marker`` applies."""

    name: str
    version: Version
    marker: Marker | None


def environments() -> Iterator[dict[str, str]]:
    """Yield the marker environments the lock is made for.

    Yields
    ------
    dict of str to str
        A complete PEP 508 environment: CPython on Linux, one of
        ``PYTHONS`` on one of ``MACHINES``.
    """
    for python in PYTHONS:
        for machine in MACHINES:
            yield {
                "implementation_name": "cpython",
                "implementation_version": f"{python}.0",
                "os_name": "posix",
                "platform_machine": machine,
                "platform_python_implementation": "CPython",
                "platform_release": "",
                "platform_system": "Linux",
                "platform_version": "",
                "python_full_version": f"{python}.0",
                "python_version": python,
                "sys_platform": "linux",
            }


def _logical_lines(text: str) -> Iterator[tuple[int, str]]:
    """Yield the lines of ``text`` with their backslash continuations joined, and their numbers."""
    number, pending = 0, ""
    for index, line in enumerate(text.splitlines(), start=1):
        if not pending:
            number = index
        if line.endswith("\\"):
            pending += line[:-1] + " "
            continue
        yield number, pending + line
        pending = ""
    if pending:
        yield number, pending


def read_lock(path: Path) -> list[Pin]:
    """Read the pins of a hash-pinned requirements file.

    Parameters
    ----------
    path : Path
        A file such as ``uv pip compile --generate-hashes`` writes: one
        ``name==version [; marker] --hash=...`` entry a logical line, lines
        continued with a backslash, ``#`` comments.

    Returns
    -------
    list of Pin
        The entries in file order.

    Raises
    ------
    LockError
        If the file is unreadable, or an entry is not an exact pin with a hash.
    """
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as error:
        raise LockError(f"cannot read {path}: {error}") from None
    pins = []
    for number, line in _logical_lines(text):
        line = line.split(" #", 1)[0].strip()
        if not line or line.startswith("#"):
            continue
        spec = HASH.sub("", f" {line}").strip()
        # quote the entry's name and version only: its hashes and the padding
        # of its continued lines would make a message of hundreds of characters
        where = f"{path}:{number}: {spec.split(';')[0].split()[0][:80]!r}"
        try:
            requirement = Requirement(spec)
        except InvalidRequirement:
            raise LockError(
                f"{where} is not of the form name==version [; marker] --hash=sha256:<64 hex>"
            ) from None
        exact = list(requirement.specifier)
        if len(exact) != 1 or exact[0].operator != "==" or "*" in exact[0].version:
            raise LockError(f"{where} is not an exact pin")
        if not HASH.search(f" {line}"):
            raise LockError(f"{where} has no hash")
        pins.append(
            Pin(canonicalize_name(requirement.name), Version(exact[0].version), requirement.marker)
        )
    return pins


def read_requirements(path: Path) -> tuple[str, list[tuple[str, Requirement]]]:
    """Read the project's name and its requirements from ``pyproject.toml``.

    Parameters
    ----------
    path : Path
        The project file.

    Returns
    -------
    name : str
        The project's normalized name (requirements on the project itself,
        one extra naming another, are not looked up in the lock).
    requirements : list of (str, Requirement)
        Each requirement with the extra it belongs to (``""`` for the base
        dependencies).

    Raises
    ------
    LockError
        If the file is unreadable or a requirement cannot be parsed.
    """
    try:
        project = tomllib.loads(path.read_text(encoding="utf-8"))["project"]
        groups = {"": project.get("dependencies", [])}
        groups.update(project.get("optional-dependencies", {}))
        found = [(extra, Requirement(item)) for extra, items in groups.items() for item in items]
        return canonicalize_name(project["name"]), found
    except (OSError, UnicodeDecodeError, tomllib.TOMLDecodeError, KeyError) as error:
        raise LockError(f"cannot read {path}: {error!r}") from None
    except InvalidRequirement as error:
        raise LockError(f"{path}: {error}") from None


def unmet(pyproject: Path, lock: Path) -> list[str]:
    """List the requirements of ``pyproject`` that the lock does not meet.

    Parameters
    ----------
    pyproject : Path
        The project file.
    lock : Path
        The hash-pinned lock.

    Returns
    -------
    list of str
        One short description per unmet requirement (empty when all are met),
        e.g. ``numpy>=3 (base) is numpy 2.4.6 in the lock``.
    """
    project, requirements = read_requirements(pyproject)
    pins = read_lock(lock)
    problems = []
    for extra, requirement in requirements:
        name = canonicalize_name(requirement.name)
        if name == project:
            continue
        where = f"{requirement} ({f'extra {extra}' if extra else 'base'})"
        for env in environments():
            env = {**env, "extra": extra}
            if requirement.marker is not None and not requirement.marker.evaluate(env):
                continue
            applying = [
                pin
                for pin in pins
                if pin.name == name and (pin.marker is None or pin.marker.evaluate(env))
            ]
            python = f"Python {env['python_version']} on {env['platform_machine']}"
            if not applying:
                problems.append(f"{where} is not in the lock for {python}")
            elif len(applying) > 1:
                versions = ", ".join(str(pin.version) for pin in applying)
                problems.append(f"{where} has {len(applying)} pins for {python}: {versions}")
            elif not requirement.specifier.contains(applying[0].version, prereleases=True):
                problems.append(f"{where} is {name} {applying[0].version} in the lock")
            else:
                continue
            break  # one line per requirement, for the first environment that fails
    return problems


def main(argv: list[str] | None = None) -> int:
    """Run the check; return the exit status (0 met, 1 unmet, 2 unreadable)."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--pyproject", type=Path, default=ROOT / "pyproject.toml")
    parser.add_argument("--lock", type=Path, default=ROOT / "requirements" / "lock.txt")
    args = parser.parse_args(argv)
    try:
        problems = unmet(args.pyproject, args.lock)
    except LockError as error:
        print(f"check_lock: {error}", file=sys.stderr)
        return 2
    if problems:
        print(
            f"check_lock: {args.lock.name} does not satisfy {args.pyproject.name}: "
            f"{'; '.join(problems)}; refresh it with `{REFRESH}` and commit both",
            file=sys.stderr,
        )
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
