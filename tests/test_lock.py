"""scripts/check_lock.py: the offline check that the lock satisfies pyproject.toml."""

import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
CHECKER = REPO / "scripts" / "check_lock.py"
HASH = "--hash=sha256:" + "0" * 64

PYPROJECT = """\
[project]
name = "demo"
version = "0.1.0"
dependencies = {base}

[project.optional-dependencies]
test = {test}
"""


def pin(spec: str) -> str:
    return f"{spec} \\\n    {HASH}\n    # via demo\n"


def run(tmp_path, base, test, lock):
    pyproject = tmp_path / "pyproject.toml"
    pyproject.write_text(PYPROJECT.format(base=base, test=test))
    (tmp_path / "lock.txt").write_text("# made by hand\n" + "".join(pin(p) for p in lock))
    return subprocess.run(
        [
            sys.executable,
            str(CHECKER),
            "--pyproject",
            str(pyproject),
            "--lock",
            str(tmp_path / "lock.txt"),
        ],
        capture_output=True,
        text=True,
    )


def test_the_repository_lock_satisfies_its_pyproject():
    done = subprocess.run([sys.executable, str(CHECKER)], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert done.stdout == done.stderr == ""


@pytest.mark.parametrize(
    ("base", "test", "lock"),
    [
        (["numpy>=1.26"], ["pytest>=8"], ["numpy==2.4.6", "pytest==9.2.0"]),
        # names are compared normalized; a pin may be a pre-release
        (
            ["PyYAML>=6"],
            ["Snakemake_Interface>=1.0rc1"],
            ["pyyaml==6.0.5", "snakemake-interface==1.0rc2"],
        ),
        # a requirement whose marker applies nowhere the lock is for needs no pin
        (["numpy"], ["colorama; sys_platform == 'win32'"], ["numpy==2.4.6"]),
        # forked pins that each meet the specifier where they apply
        (
            ["numpy>=2"],
            [],
            [
                "numpy==2.4.6 ; python_full_version < '3.12'",
                "numpy==2.5.5 ; python_full_version >= '3.12'",
            ],
        ),
        # an extra naming another extra of the project itself
        (["numpy"], ["demo[other]"], ["numpy==2.4.6"]),
    ],
)
def test_a_satisfying_lock_passes(tmp_path, base, test, lock):
    done = run(tmp_path, base, test, lock)
    assert done.returncode == 0, done.stderr
    assert done.stderr == ""


@pytest.mark.parametrize(
    ("base", "test", "lock", "message"),
    [
        (["numpy>=3"], [], ["numpy==2.4.6"], "numpy>=3 (base) is numpy 2.4.6 in the lock"),
        (
            ["numpy"],
            ["pytest>=8,<9"],
            ["numpy==2.4.6", "pytest==9.2.0"],
            "pytest<9,>=8 (extra test) is pytest 9.2.0 in the lock",
        ),
        (
            ["numpy"],
            ["scipy>=1.11"],
            ["numpy==2.4.6"],
            "scipy>=1.11 (extra test) is not in the lock for Python 3.11",
        ),
        (
            ["numpy"],
            ["tomli; python_version < '3.12'"],
            ["numpy==2.4.6"],
            "is not in the lock for Python 3.11",
        ),
        (
            ["numpy>=2.5"],
            [],
            [
                "numpy==2.4.6 ; python_full_version < '3.12'",
                "numpy==2.5.5 ; python_full_version >= '3.12'",
            ],
            "numpy>=2.5 (base) is numpy 2.4.6 in the lock",
        ),
        (["numpy"], [], ["numpy==2.4.6", "numpy==2.5.5"], "has 2 pins for Python 3.11"),
    ],
)
def test_an_unmet_requirement_fails_with_one_line_naming_it_and_the_refresh(
    tmp_path, base, test, lock, message
):
    done = run(tmp_path, base, test, lock)
    assert done.returncode == 1
    assert done.stdout == ""
    assert len(done.stderr.splitlines()) == 1
    assert message in done.stderr
    assert "bash scripts/lock.sh" in done.stderr


def test_every_unmet_requirement_is_on_the_one_line(tmp_path):
    done = run(tmp_path, ["numpy>=3", "pandas"], ["ruff"], ["numpy==2.4.6"])
    assert done.returncode == 1 and len(done.stderr.splitlines()) == 1
    assert all(name in done.stderr for name in ("numpy>=3", "pandas (base)", "ruff (extra test)"))


@pytest.mark.parametrize(
    "lock",
    [
        "numpy>=2.4 \\\n    " + HASH + "\n",  # not an exact pin
        "numpy==2.4.* \\\n    " + HASH + "\n",
        "numpy==2.4.6\n",  # no hash
        "not a requirement (\n",
    ],
)
def test_a_lock_that_is_not_hash_pinned_is_refused(tmp_path, lock):
    (tmp_path / "pyproject.toml").write_text(PYPROJECT.format(base=["numpy"], test=[]))
    (tmp_path / "lock.txt").write_text(lock)
    done = subprocess.run(
        [
            sys.executable,
            str(CHECKER),
            "--pyproject",
            str(tmp_path / "pyproject.toml"),
            "--lock",
            str(tmp_path / "lock.txt"),
        ],
        capture_output=True,
        text=True,
    )
    assert done.returncode == 2 and done.stderr.startswith("check_lock: ")


def test_a_missing_file_is_exit_2(tmp_path):
    done = subprocess.run(
        [sys.executable, str(CHECKER), "--lock", str(tmp_path / "absent.txt")],
        capture_output=True,
        text=True,
    )
    assert done.returncode == 2 and "cannot read" in done.stderr


@pytest.mark.parametrize("script", ["check_lock.py", "check_venv.py"])
def test_a_python_without_packaging_is_told_in_one_line_to_use_the_venv(script):
    # -S: no site-packages, so no packaging, as the operating system's python3
    bare, env = [sys.executable, "-S"], {"PATH": "/usr/bin:/bin"}
    probe = subprocess.run([*bare, "-c", "import packaging"], env=env, capture_output=True)
    assert probe.returncode != 0
    done = subprocess.run(
        [*bare, str(REPO / "scripts" / script)], env=env, capture_output=True, text=True
    )
    assert done.returncode == 2  # cannot check; 1 would say the lock or venv is wrong
    assert done.stdout == ""
    assert len(done.stderr.splitlines()) == 1
    assert done.stderr.startswith(f"{script[:-3]}: ") and ".venv/bin/python" in done.stderr


@pytest.mark.parametrize("script", ["check_lock.py", "check_venv.py"])
def test_a_lock_cut_inside_a_hash_is_named_by_its_entry_only(tmp_path, script):
    text = (REPO / "requirements" / "lock.txt").read_text()
    cut = text.index("--hash=sha256:", text.index("ast-serialize==")) + 30
    lock = tmp_path / "lock.txt"
    lock.write_text(text[:cut])
    done = subprocess.run(
        [sys.executable, str(REPO / "scripts" / script), "--lock", str(lock)],
        capture_output=True,
        text=True,
    )
    assert done.returncode == 2
    assert len(done.stderr.splitlines()) == 1
    assert "'ast-serialize==0.13.1'" in done.stderr and text[cut - 16 : cut] not in done.stderr
    assert "  " not in done.stderr and len(done.stderr) < 200
