"""Which environment a file was made in (environment): named by what is installed."""

import hashlib
import json
import shutil
import subprocess
import sys
from importlib.metadata import version

from checkout import REPO

from piperobot.environment import environment_id, installed, lock_differences

HASH = "--hash=sha256:" + "0" * 64
PROBE = (
    "import json; from piperobot.environment import environment_id, lock_differences; "
    "print(json.dumps([environment_id(), lock_differences()]))"
)


def _lock(tmp_path, *pins):
    path = tmp_path / "lock.txt"
    entries = "".join(f"{pin} \\\n    {HASH}\n    # via x\n" for pin in pins)
    path.write_text("# by hand\n" + entries)
    lock_differences.cache_clear()
    environment_id.cache_clear()
    return path


def _lock_id(path):
    return f"lock sha256:{hashlib.sha256(path.read_bytes()).hexdigest()[:16]}"


def test_an_environment_holding_every_pin_is_named_by_the_lock(tmp_path):
    # names as the lock may spell them, matched normalized (PEP 503)
    lock = _lock(tmp_path, f"NumPy=={version('numpy')}", f"PyYAML=={version('pyyaml')}")
    assert lock_differences(lock) == {}
    assert environment_id(lock) == _lock_id(lock)


def test_a_pin_at_another_version_or_missing_makes_it_unlocked_and_is_recorded(tmp_path):
    lock = _lock(
        tmp_path,
        "numpy==0.1",
        "no-such-package==1.0 ; python_version >= '3.11'",
        f"pyyaml=={version('pyyaml')}",
    )
    assert lock_differences(lock) == {
        "numpy": f"{version('numpy')} (lock 0.1)",
        "no-such-package": "not installed (lock 1.0)",
    }
    assert environment_id(lock) == "unlocked"


def test_pins_for_other_pythons_piperobot_and_unpinned_packages_do_not_count(tmp_path):
    lock = _lock(
        tmp_path,
        "colorama==0.0.1 ; sys_platform == 'win32'",
        "no-such-package==1.0 ; python_version < '3'",
        "piperobot==0.0.0",  # the editable install of the checkout
        f"numpy=={version('numpy')}",
    )
    assert "pytest" in installed()  # installed, not in this lock: no difference
    assert lock_differences(lock) == {}
    assert environment_id(lock) == _lock_id(lock)


def test_an_unreadable_lock_is_unlocked(tmp_path):
    lock = tmp_path / "lock.txt"
    lock.write_text("numpy==2.4.6 \\\n    --hash=sha256:0f")  # cut inside a hash
    lock_differences.cache_clear()
    environment_id.cache_clear()
    assert environment_id(lock) == "unlocked"
    assert list(lock_differences(lock)) == ["lock.txt"]
    assert environment_id(tmp_path / "absent.txt") == "unlocked"


def test_a_lock_with_a_marker_that_does_not_parse_is_unlocked_in_one_entry(tmp_path):
    lock = _lock(tmp_path, f"numpy=={version('numpy')}", "foo==1.0 ; python_version >>> '3'")
    assert environment_id(lock) == "unlocked"
    (entry,) = lock_differences(lock).items()
    assert entry[0] == "lock.txt" and entry[1].startswith("cannot be read (a marker")


def test_every_pin_of_a_name_that_applies_is_compared(tmp_path):
    # two pins whose markers both hold here, the installed version second
    lock = _lock(
        tmp_path,
        "numpy==0.1 ; python_version >= '3.11'",
        f"numpy=={version('numpy')} ; python_version >= '3'",
    )
    assert lock_differences(lock) == {
        "numpy": f"pinned 2 times for this Python (0.1, {version('numpy')})"
    }
    # one of them for another Python: only the other applies
    lock = _lock(
        tmp_path,
        "numpy==0.1 ; python_version >= '3.11'",
        f"numpy=={version('numpy')} ; python_version < '3'",
    )
    assert lock_differences(lock) == {"numpy": f"{version('numpy')} (lock 0.1)"}


def test_the_name_agrees_with_pip_freeze_as_check_venv_reads_it():
    done = subprocess.run(
        [sys.executable, str(REPO / "scripts" / "check_venv.py")], capture_output=True, text=True
    )
    assert done.returncode in (0, 1), done.stderr
    # check_venv also lists packages the lock does not name; those do not change the name
    differ = {
        line.split()[1].rstrip(":")
        for line in done.stderr.splitlines()
        if " in the lock" in line and "differs from" not in line
    }
    lock_differences.cache_clear()
    environment_id.cache_clear()
    assert set(lock_differences()) == differ
    assert (environment_id() == "unlocked") == bool(differ)


def test_another_version_installed_by_pip_names_the_environment_unlocked(tmp_path):
    # the lock pins mypy-extensions 1.2.0; pip's distribution is named mypy_extensions
    target = tmp_path / "site"
    pip = [sys.executable, "-m", "pip", "install", "--quiet", "--no-deps", "--target"]
    subprocess.run([*pip, str(target), "mypy_extensions==1.1.0"], check=True)
    env = {"PYTHONPATH": f"{target}:{REPO / 'src'}", "PATH": "/usr/bin:/bin"}
    probe = subprocess.run(
        [sys.executable, "-c", PROBE], env=env, capture_output=True, text=True, check=True
    )
    name, differ = json.loads(probe.stdout)
    assert name == "unlocked"
    assert differ["mypy-extensions"] == "1.1.0 (lock 1.2.0)"


def test_pyproject_does_not_name_the_environment(tmp_path):
    # a comment in pyproject.toml used to name every file "unlocked"
    root = tmp_path / "piperobot"
    shutil.copytree(REPO / "src", root / "src", ignore=shutil.ignore_patterns("*.egg-info"))
    shutil.copytree(REPO / "requirements", root / "requirements")
    pyproject = (REPO / "pyproject.toml").read_text()
    (root / "pyproject.toml").write_text(pyproject + "# a comment\n")
    env = {"PYTHONPATH": str(root / "src"), "PATH": "/usr/bin:/bin"}
    probe = subprocess.run(
        [sys.executable, "-c", PROBE], env=env, capture_output=True, text=True, check=True
    )
    lock_differences.cache_clear()
    environment_id.cache_clear()
    assert json.loads(probe.stdout) == [environment_id(), lock_differences()]


def test_the_id_is_read_once_per_process(tmp_path):
    path = _lock(tmp_path, f"numpy=={version('numpy')}")
    first = environment_id(path)
    path.write_text("numpy==0.1 \\\n    " + HASH + "\n")
    assert environment_id(path) == first  # cached: the lock and packages of its start
