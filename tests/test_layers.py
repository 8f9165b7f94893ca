"""The package's imports point down its layers and close no loop (docs/development.md)."""

import ast
from graphlib import CycleError, TopologicalSorter

from checkout import REPO

SRC = REPO / "src"
#: The layers, from the ground up, written out here rather than read from the
#: code: a module imports only from its own layer or the ones below it.
LAYERS = (
    # leaves: they import nothing of the package
    {
        "atomic",
        "config_errors",
        "environment",
        "fit",
        "imports",
        "progress",
        "numerics.stepping",
        "numerics.integrators",
        "numerics.interpolation",
    },
    {"config"},
    {"numerics.*", "io", "outputs"},
    {"metrics", "plan"},
    {"studies.*", "casedata", "chunkjob", "jobs", "configfile", "baseline"},
    {"latex.*", "plotting.*", "htmltable"},
    {"cli"},
)


def _name(path):
    parts = list(path.relative_to(SRC / "piperobot").with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


MODULES = {_name(p): p for p in (SRC / "piperobot").rglob("*.py") if _name(p)}


def _layer(module):
    for number, names in enumerate(LAYERS):
        if module in names or any(n.endswith(".*") and module.startswith(n[:-1]) for n in names):
            return number
    raise AssertionError(f"piperobot.{module} is in no layer of this test")


def _imports(module):
    """The package's modules that ``module`` imports, at the top or inside functions."""
    found = set()
    for node in ast.walk(ast.parse(MODULES[module].read_text())):
        names = []
        if isinstance(node, ast.ImportFrom) and (node.module or "").startswith("piperobot"):
            base = node.module.removeprefix("piperobot").lstrip(".")
            names = [base] + [f"{base}.{a.name}".lstrip(".") for a in node.names]
        elif isinstance(node, ast.Import):
            names = [a.name.removeprefix("piperobot").lstrip(".") for a in node.names]
            names = [
                n for n, a in zip(names, node.names, strict=True) if a.name.startswith("piperobot")
            ]
        found |= {n for n in names if n in MODULES and n != module}
    return found


GRAPH = {module: _imports(module) for module in MODULES}


def test_every_module_has_a_layer_and_imports_only_its_own_or_lower_ones():
    upward = [
        f"{m} (layer {_layer(m)}) imports {d} (layer {_layer(d)})"
        for m, deps in GRAPH.items()
        for d in deps
        if _layer(d) > _layer(m)
    ]
    assert upward == []


def test_the_leaves_import_nothing_of_the_package():
    assert {m: GRAPH[m] for m in LAYERS[0] if GRAPH[m]} == {}


def test_no_modules_import_each_other_in_a_loop():
    try:
        TopologicalSorter(GRAPH).prepare()
    except CycleError as error:
        raise AssertionError(f"an import loop: {error.args[1]}") from None


def test_the_test_sees_the_imports_it_checks():
    # a reading that found no imports would pass the tests above
    assert "numerics.phases" in GRAPH["numerics.steady"]
    assert "studies.design" in GRAPH["cli"]  # a lazy import, inside a function
    assert sum(map(len, GRAPH.values())) > 60
