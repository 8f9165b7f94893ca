"""Which environment a file was made in (environment)."""

import hashlib

from checkout import REPO

from piperobot.environment import environment_id


def _stamp(prefix, text):
    (prefix / "piperobot-setup").write_text(text)
    environment_id.cache_clear()
    return environment_id(str(prefix))


def test_an_environment_set_up_from_this_lock_is_named_by_the_lock(tmp_path):
    lock = (REPO / "requirements" / "lock.txt").read_bytes()
    project = (REPO / "pyproject.toml").read_bytes()
    installed = hashlib.sha256(lock + project).hexdigest()  # as setup.sh's sha256sum
    name = _stamp(tmp_path, f"locked {installed}\n")
    assert name == f"lock sha256:{hashlib.sha256(lock).hexdigest()[:16]}"


def test_any_other_environment_is_unlocked(tmp_path):
    assert _stamp(tmp_path, "unlocked\n") == "unlocked"
    assert _stamp(tmp_path, "locked 0123\n") == "unlocked"  # an older lock
    (tmp_path / "piperobot-setup").unlink()
    environment_id.cache_clear()
    assert environment_id(str(tmp_path)) == "unlocked"
