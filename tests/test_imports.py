"""The package files a script runs, from its imports (imports)."""

import importlib
import json
import os
import subprocess
import sys
from pathlib import Path

from checkout import REPO

from piperobot.imports import code_files, root_exports

SRC = REPO / "src"


def _names(files, src=SRC):
    return {str(p.relative_to(src)) for p in files}


#: A package of its own, each kind of edge once; the files a script of it
#: runs are written out below, not computed by the code under test.
TOY = {
    "__init__.py": 'EXPORTS = {"piperobot.solve": ("run",)}\n',
    "solve.py": "import piperobot.util.maths\n",
    "util/__init__.py": "",
    "util/maths.py": "",
    "util/unused.py": "",
    "draw/__init__.py": "",
    "draw/figure.py": "from piperobot.util import unused\n",
    "late.py": "def later():\n    from piperobot.draw.figure import draw\n",
    "loop_a.py": "import piperobot.loop_b\n",
    "loop_b.py": "import piperobot.loop_a\n",
    "untouched.py": "import piperobot.draw.figure\n",
}


def _toy(tmp_path):
    src = tmp_path / "src"
    for name, text in TOY.items():
        path = src / "piperobot" / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
    return src


def test_every_kind_of_import_is_an_edge_and_nothing_else_is(tmp_path):
    src = _toy(tmp_path)
    script = tmp_path / "job.py"
    script.write_text(
        "import json\n"
        "from piperobot import run\n"  # a root export: the module that defines it
        "import piperobot.late\n"
        "from piperobot.loop_a import x\n"  # a name from a module: that module
    )
    # the mistakes caught: a root export not followed to its module, a lazy
    # import inside a function skipped, `from package import module` read as
    # a name, a package's __init__.py left out, a cycle never ending, or a
    # module the script does not reach (untouched.py) counted in
    assert _names(code_files(script, src), src) == {
        "piperobot/__init__.py",
        "piperobot/solve.py",
        "piperobot/util/__init__.py",
        "piperobot/util/maths.py",
        "piperobot/late.py",
        "piperobot/draw/__init__.py",
        "piperobot/draw/figure.py",
        "piperobot/util/unused.py",
        "piperobot/loop_a.py",
        "piperobot/loop_b.py",
    }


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

    table = root_exports(SRC)
    # the mistake caught: a table read from the source that misses names the
    # package exports (or has names it does not), which no job would rerun for
    assert sorted(table) == piperobot.__all__
    for name, module in table.items():
        value = getattr(piperobot, name)
        assert getattr(importlib.import_module(module), name) is value
        assert getattr(value, "__module__", module) == module, name


#: Run in a child: for each script, the package modules Python loads when its
#: import statements run (lazy ones too), one fresh package per script.
LOADED = """
import ast, json, sys
found = {}
for script in sys.argv[1:]:
    for name in [m for m in sys.modules if m == "piperobot" or m.startswith("piperobot.")]:
        del sys.modules[name]
    for node in ast.walk(ast.parse(open(script).read())):
        if isinstance(node, (ast.Import, ast.ImportFrom)):
            exec(compile(ast.Module([node], []), script, "exec"), {})
    found[script] = sorted(
        m.__file__ for n, m in sys.modules.items()
        if (n == "piperobot" or n.startswith("piperobot.")) and getattr(m, "__file__", None)
    )
print(json.dumps(found))
"""


def test_each_workflow_script_depends_on_every_module_python_loads_for_it():
    # the expected files come from Python's importer, not from the code under
    # test: the mistake caught is a module a job runs but the Snakefile does
    # not list as its input, so that editing it would not rerun the job
    scripts = sorted(str(p) for p in (REPO / "workflow" / "scripts").glob("*.py"))
    env = dict(
        os.environ, PYTHONPATH=os.pathsep.join([str(SRC), os.environ.get("PYTHONPATH", "")])
    )
    child = subprocess.run(
        [sys.executable, "-c", LOADED, *scripts],
        capture_output=True,
        text=True,
        env=env,
        timeout=300,
        check=True,
    )
    loaded = json.loads(child.stdout)
    for script in scripts:
        python = _names(Path(f) for f in loaded[script])
        assert "piperobot/__init__.py" in python  # it ran this checkout's package
        assert python - _names(code_files(script, SRC)) == set(), script
