"""The package files a script runs, from its imports (imports)."""

import importlib
from pathlib import Path

from checkout import REPO

from piperobot.imports import code_files, imported_modules, root_exports

SRC = REPO / "src"
PACKAGE = SRC / "piperobot"


def _names(files):
    return {str(p.relative_to(SRC)) for p in files}


def test_lazy_imports_and_root_exports_are_edges(tmp_path):
    script = tmp_path / "job.py"
    script.write_text(
        "from piperobot import simulate\ndef later():\n    from piperobot.studies import design\n"
    )
    files = _names(code_files(script, SRC))
    # simulate is exported by the root from numerics.methods; the lazy import
    # inside a function is followed too, with everything they import
    assert "piperobot/numerics/methods.py" in files
    assert "piperobot/studies/design.py" in files
    assert "piperobot/numerics/batch.py" in files  # imported by studies.design
    assert {"piperobot/__init__.py", "piperobot/studies/__init__.py"} <= files
    assert "piperobot/plotting/cases.py" not in files


def test_every_root_export_is_defined_where_the_table_says():
    import piperobot

    for name, module in root_exports(SRC).items():
        value = getattr(piperobot, name)
        assert getattr(importlib.import_module(module), name) is value
        assert getattr(value, "__module__", module) == module, name


def test_each_workflow_script_depends_on_every_module_it_imports():
    exports = root_exports(SRC)
    for script in sorted((REPO / "workflow" / "scripts").glob("*.py")):
        files = _names(code_files(script, SRC))
        for module in imported_modules(script.read_text(), exports):
            path = Path(*module.split("."))
            assert {f"{path}.py", f"{path}/__init__.py"} & files or not (
                SRC / f"{path}.py"
            ).exists(), (script.name, module)
