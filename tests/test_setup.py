"""The README's setup on a stock Debian or Ubuntu Python, which refuses `pip install` (PEP 668).

The operating system's python3 carries an EXTERNALLY-MANAGED marker; the
setup must work with it first on PATH by making and using the project's
virtual environment. About a minute: it installs the package and its
dependencies into a new environment.
"""

import os
import subprocess
from pathlib import Path

import pytest
from checkout import checkout

pytestmark = pytest.mark.pipeline

OS_PYTHON = Path("/usr/bin/python3")
STOCK_PATH = "/usr/sbin:/usr/bin:/sbin:/bin"


def _marker(python: Path) -> Path:
    stdlib = subprocess.run(
        [str(python), "-c", "import sysconfig; print(sysconfig.get_path('stdlib'))"],
        capture_output=True,
        text=True,
        check=True,
    ).stdout.strip()
    return Path(stdlib) / "EXTERNALLY-MANAGED"


def test_setup_makes_a_venv_where_the_os_python_refuses_pip(tmp_path):
    assert OS_PYTHON.exists() and _marker(OS_PYTHON).exists(), (
        "this test needs the OS python3 of Debian 12 / Ubuntu 24.04, marked EXTERNALLY-MANAGED"
    )
    env = {"PATH": STOCK_PATH, "HOME": os.environ.get("HOME", "/root"), "LANG": "C.UTF-8"}
    refused = subprocess.run(
        ["python3", "-m", "pip", "install", "--dry-run", "piperobot"],
        env=env,
        capture_output=True,
        text=True,
    )
    assert refused.returncode != 0 and "externally-managed-environment" in refused.stderr
    root = checkout(tmp_path / "piperobot")
    setup = subprocess.run(
        ["bash", "scripts/setup.sh"],
        cwd=root,
        env=env,
        capture_output=True,
        text=True,
        timeout=900,
    )
    assert setup.returncode == 0, setup.stderr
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
    again = subprocess.run(
        ["bash", "scripts/setup.sh"],
        cwd=root,
        env=env,
        capture_output=True,
        text=True,
        timeout=900,
    )
    assert again.returncode == 0 and "creating the virtual environment" not in again.stderr
