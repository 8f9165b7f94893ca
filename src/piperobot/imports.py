"""The package files a script runs, found by following its imports through the package.

The Snakefile lists these files as inputs of the rule that runs the script,
so that an edit of any module a job imports, directly or not, reruns the job.
Every ``import`` statement counts, those inside functions too (a lazy import
is an edge all the same), and a name imported from the package root is
followed through the root's table of lazy exports, :data:`piperobot.EXPORTS`.
"""

from __future__ import annotations

import ast
import functools
from pathlib import Path

PACKAGE = "piperobot"


def module_file(src: Path, module: str) -> Path | None:
    """Return the file of ``module`` (dotted) under ``src``, or None if it is not a module."""
    base = src.joinpath(*module.split("."))
    for candidate in (base.with_suffix(".py"), base / "__init__.py"):
        if candidate.is_file():
            return candidate
    return None


def root_exports(src: Path) -> dict[str, str]:
    """Map each name the package root exports lazily to the module that defines it."""
    tree = ast.parse((src / PACKAGE / "__init__.py").read_text(encoding="utf-8"))
    for node in tree.body:
        if isinstance(node, ast.AnnAssign | ast.Assign):
            targets = [node.target] if isinstance(node, ast.AnnAssign) else node.targets
            if any(isinstance(t, ast.Name) and t.id == "EXPORTS" for t in targets):
                table = ast.literal_eval(node.value)  # type: ignore[arg-type]
                return {name: module for module, names in table.items() for name in names}
    return {}


def imported_modules(source: str, exports: dict[str, str]) -> set[str]:
    """Dotted names of the package modules that ``source`` imports anywhere in its body."""
    found: set[str] = set()
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Import):
            found |= {alias.name for alias in node.names}
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            found.add(node.module)
            for alias in node.names:
                if node.module == PACKAGE and alias.name in exports:
                    found.add(exports[alias.name])
                else:  # ``from piperobot.numerics import batch`` imports a module
                    found.add(f"{node.module}.{alias.name}")
    return {name for name in found if name == PACKAGE or name.startswith(PACKAGE + ".")}


def code_files(script: str | Path, src: str | Path) -> list[Path]:
    """Every package file that running ``script`` imports, sorted.

    Parameters
    ----------
    script : str or Path
        A Python file (a workflow script, say).
    src : str or Path
        The folder that holds the package.

    Returns
    -------
    list of Path
        The modules reached from the script's imports, each with the
        ``__init__.py`` of every package above it (importing a module runs
        them).
    """
    src = Path(src)
    exports = root_exports(src)
    exports_key = tuple(sorted(exports.items()))
    todo = sorted(imported_modules(Path(script).read_text(encoding="utf-8"), exports))
    seen: set[str] = set()
    files: set[Path] = set()
    while todo:
        module = todo.pop()
        if module in seen:
            continue
        seen.add(module)
        path = module_file(src, module)
        if path is None:
            continue  # a name imported from a module, not a module
        files.add(path)
        parts = module.split(".")
        parents = [".".join(parts[:k]) for k in range(1, len(parts))]
        todo += parents + sorted(_module_imports(path, path.stat().st_mtime_ns, exports_key))
    return sorted(files)


@functools.cache
def _module_imports(
    path: Path, mtime_ns: int, exports: tuple[tuple[str, str], ...]
) -> frozenset[str]:
    """:func:`imported_modules` of one file, parsed once per version of it.

    The Snakefile asks for the code files of every rule, and the rules share
    most modules: parsing each once makes a no-op run a second shorter.
    """
    return frozenset(imported_modules(path.read_text(encoding="utf-8"), dict(exports)))
