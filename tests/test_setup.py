"""The README's setup on a stock Debian or Ubuntu Python, which refuses `pip install` (PEP 668).

The operating system's python3 carries an EXTERNALLY-MANAGED marker; the
setup must work with it first on PATH by making and using the project's
virtual environment. The test that installs the package and its
dependencies into a new environment takes half a minute and is marked
``pipeline``; the refusals, which stop before anything is installed, take
milliseconds and run in the quick loop.
"""

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
from checkout import REPO, checkout

OS_PYTHON = Path("/usr/bin/python3")
STOCK_PATH = "/usr/sbin:/usr/bin:/sbin:/bin"
PROBE = (
    "import json; from piperobot.environment import environment_id, lock_differences; "
    "print(json.dumps([environment_id(), lock_differences()]))"
)


def _marker(python: Path) -> Path:
    stdlib = subprocess.run(
        [str(python), "-c", "import sysconfig; print(sysconfig.get_path('stdlib'))"],
        capture_output=True,
        text=True,
        check=True,
    ).stdout.strip()
    return Path(stdlib) / "EXTERNALLY-MANAGED"


def _setup(root, base=None, **env):
    """Run setup.sh in ``root`` with ``base`` (default: this process's environment) and ``env``."""
    return subprocess.run(
        ["bash", "scripts/setup.sh"],
        cwd=root,
        env={**(os.environ if base is None else base), **env},
        capture_output=True,
        text=True,
        timeout=900,
    )


def _script_only(folder: Path) -> Path:
    (folder / "scripts").mkdir(parents=True)
    (folder / "scripts" / "setup.sh").write_bytes((REPO / "scripts" / "setup.sh").read_bytes())
    return folder


@pytest.mark.parametrize("char", ["$", "{", "}", '"', "`", ":", "\t", "\n"])
def test_a_path_the_venv_cannot_carry_is_refused_before_anything_is_installed(tmp_path, char):
    # with $, setup.sh installed every dependency, then failed building piperobot
    root = _script_only(tmp_path / f"a{char}b")
    done = _setup(root)
    assert done.returncode == 2
    assert len(done.stderr.splitlines()) == 1 and "cannot carry" in done.stderr
    named = {"\t": "a tab", "\n": "a newline"}.get(char, char)
    assert f"holds {named}," in done.stderr
    assert not (root / ".venv").exists()


def test_a_path_with_spaces_quotes_and_unicode_is_not_refused(tmp_path):
    root = _script_only(tmp_path / "a b'c#%é\\d")
    done = _setup(root, PYTHON="/nonexistent/python3")  # stops at the next check
    assert "cannot carry" not in done.stderr and "runs no Python" in done.stderr


def test_python_naming_no_interpreter_is_an_error_that_says_how_to_start_over(tmp_path):
    root = _script_only(tmp_path / "piperobot")
    subprocess.run([sys.executable, "-m", "venv", "--without-pip", root / ".venv"], check=True)
    done = _setup(root, PYTHON="/nonexistent/python3")
    assert done.returncode == 2 and "setup: done" not in done.stderr
    assert "rm -rf .venv && PYTHON=/path/to/python3 bash scripts/setup.sh" in done.stderr


def test_python_naming_another_interpreter_than_the_venvs_is_an_error(tmp_path):
    # .venv is made for real; the other interpreter is one that answers as a
    # Python of another version and installation would (a newcomer's machine
    # has only one Python, so the test cannot count on a second)
    base = getattr(sys, "_base_executable", sys.executable)
    other = tmp_path / "bin" / "python3"
    other.parent.mkdir()
    other.write_text(f"#!/bin/sh\nexec {base} -c 'print(\"3.99.0 in /opt/another-python\")'\n")
    other.chmod(0o755)
    root = _script_only(tmp_path / "piperobot")
    subprocess.run([base, "-m", "venv", "--without-pip", root / ".venv"], check=True)
    done = _setup(root, PYTHON=str(other))
    assert done.returncode == 2 and "setup: done" not in done.stderr
    assert "(Python 3.99.0 in /opt/another-python)" in done.stderr
    assert f"rm -rf .venv && PYTHON={other} bash scripts/setup.sh" in done.stderr


def _probe(root):
    done = subprocess.run(
        [str(root / ".venv" / "bin" / "python"), "-c", PROBE],
        capture_output=True,
        text=True,
        check=True,
    )
    return json.loads(done.stdout)


@pytest.mark.pipeline
def test_setup_on_the_os_python_makes_one_venv_two_runs_share_named_by_what_is_installed(
    tmp_path,
):
    # one environment installed (a minute) serves every check: the OS python
    # refuses pip; two runs at once take turns; the venv is the OS python's
    # and nothing goes outside it; a rerun changes nothing; the environment is
    # named by what is installed, and another numpy is put back
    assert OS_PYTHON.exists() and _marker(OS_PYTHON).exists(), (
        "this test needs the OS python3 of Debian 12 / Ubuntu 24.04, marked EXTERNALLY-MANAGED"
    )
    env = {"PATH": STOCK_PATH, "HOME": os.environ.get("HOME", "/root"), "LANG": "C.UTF-8"}
    # pip's byte-compiling of every installed module is half of the install's
    # time and none of setup.sh's logic; this venv is thrown away
    env["PIP_NO_COMPILE"] = "1"
    refused = subprocess.run(
        ["python3", "-m", "pip", "install", "--dry-run", "piperobot"],
        env=env,
        capture_output=True,
        text=True,
    )
    assert refused.returncode != 0 and "externally-managed-environment" in refused.stderr
    root = checkout(tmp_path / "piperobot")

    # the test holds setup.sh's lock; both runs must say they wait, then both succeed
    holder = subprocess.Popen(
        ["flock", str(root / ".setup.lock"), "-c", "echo held; read line"],
        stdin=subprocess.PIPE,
        stdout=subprocess.PIPE,
        text=True,
    )
    assert holder.stdout.readline() == "held\n"
    runs = [
        subprocess.Popen(
            ["bash", "scripts/setup.sh"], cwd=root, env=env, stderr=subprocess.PIPE, text=True
        )
        for _ in range(2)
    ]
    for run in runs:
        assert "waiting for the other run" in run.stderr.readline()
    holder.communicate("\n")
    outputs = [run.communicate(timeout=900)[1] for run in runs]
    assert [run.returncode for run in runs] == [0, 0], outputs
    assert sum("installing the locked versions" in text for text in outputs) == 1
    assert sum("creating the virtual environment" in text for text in outputs) == 1

    venv_python = root / ".venv" / "bin" / "python"
    probe = subprocess.run(
        [
            str(venv_python),
            "-c",
            "import sys, piperobot, snakemake, matplotlib, pytest; print(sys.prefix)",
        ],
        capture_output=True,
        text=True,
        check=True,
    )
    assert Path(probe.stdout.strip()) == root / ".venv"
    assert (root / ".venv" / "bin" / "snakemake").exists()
    # the venv was made from the OS python, and nothing went into the OS python
    config = (root / ".venv" / "pyvenv.cfg").read_text()
    assert "home = /usr/bin" in config
    outside = subprocess.run(
        [str(OS_PYTHON), "-c", "import piperobot.config"], env=env, capture_output=True, cwd="/"
    )
    assert outside.returncode != 0
    # running it again is quick and changes nothing
    again = _setup(root, env)
    assert again.returncode == 0 and "creating the virtual environment" not in again.stderr
    assert "installing the locked versions" not in again.stderr
    lock_id, differ = _probe(root)
    assert lock_id.startswith("lock sha256:") and differ == {}

    # another numpy: the environment is unlocked, and setup.sh puts the lock's back
    pip = [str(venv_python), "-m", "pip", "install", "--quiet"]
    subprocess.run([*pip, "--no-deps", "numpy==2.3.5"], check=True)
    assert _probe(root) == ["unlocked", {"numpy": "2.3.5 (lock 2.4.6)"}]
    again = _setup(root, env)
    assert again.returncode == 0 and "numpy 2.3.5 (lock 2.4.6)" in again.stderr
    assert "installing the locked versions" in again.stderr
    assert _probe(root) == [lock_id, {}]

    # a comment in pyproject.toml changes neither the packages nor the name
    with (root / "pyproject.toml").open("a") as file:
        file.write("# a comment\n")
    again = _setup(root, env)
    assert again.returncode == 0 and "installing the locked versions" not in again.stderr
    assert _probe(root) == [lock_id, {}]
