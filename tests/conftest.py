import os
from pathlib import Path

import pytest
import quickloop
from builds import ALWAYS, small_checkout, snakemake
from checkout import REPO, checkout

from piperobot.config import ModelParams


def pytest_configure(config):
    # the quick loop leaves out the sweeps, and draws fewer examples (tests/quickloop.py)
    quickloop.quick = "not sweep" in (config.option.markexpr or "")


#: The session's builds: under pytest-xdist every test of one build runs in the
#: worker that made it (``--dist loadgroup``, pyproject.toml), so no build is made twice.
SHARED_BUILDS = ("small_builds", "paper_build")


def pytest_collection_modifyitems(config, items):
    if not config.pluginmanager.hasplugin("xdist"):
        return  # -p no:xdist: one process, whose sessions are shared anyway
    for item in items:
        shared = [name for name in SHARED_BUILDS if name in item.fixturenames]
        if shared:
            item.add_marker(pytest.mark.xdist_group(shared[0]))


@pytest.fixture
def paper_params() -> ModelParams:
    return ModelParams()


@pytest.fixture(scope="session")
def small_builds(tmp_path_factory):
    """The small study (tests/small.yaml) built twice, in two folders, PDF included."""
    roots = []
    for name in ("first", "second"):
        root = small_checkout(tmp_path_factory.mktemp(name) / "piperobot")
        (root / "always.yaml").write_text(ALWAYS)
        result = snakemake(root, "--configfile", "always.yaml")
        (root / "build-output.txt").write_text(result.stdout + result.stderr)
        roots.append(root)
    return roots


#: A finished build of the paper (the default config, PDF included) for the
#: tests to read instead of building it: .ci/run passes its own rebuild's.
PAPER_BUILD = "PIPEROBOT_TEST_PAPER_BUILD"


#: What a build is made from: a given build must have been made from these.
_SOURCES = ("Snakefile", "config.yaml", "workflow", "src/piperobot", "paper")


def _tree(path: Path) -> dict[str, bytes]:
    if path.is_file():
        return {"": path.read_bytes()}
    return {
        str(p.relative_to(path)): p.read_bytes()
        for p in sorted(path.rglob("*"))
        if p.is_file() and "__pycache__" not in p.parts
    }


@pytest.fixture(scope="session")
def paper_build(tmp_path_factory) -> Path:
    """The paper built in full, once: the folder of $PIPEROBOT_TEST_PAPER_BUILD, or a new build.

    The tests that take it only read it.
    """
    if given := os.environ.get(PAPER_BUILD):
        root = Path(given)
        assert (root / "results" / "paper" / "main.pdf").is_file(), (
            f"{PAPER_BUILD}={given} holds no finished build of the paper"
        )
        stale = [name for name in _SOURCES if _tree(root / name) != _tree(REPO / name)]
        assert not stale, f"{PAPER_BUILD}={given} was built from other sources: {stale}"
        return root
    root = checkout(tmp_path_factory.mktemp("paper") / "piperobot")
    (root / "always.yaml").write_text(ALWAYS)
    snakemake(root, "--configfile", "always.yaml")
    return root
