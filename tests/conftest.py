import pytest
from builds import ALWAYS, snakemake
from checkout import checkout

from piperobot.config import ModelParams


@pytest.fixture
def paper_params() -> ModelParams:
    return ModelParams()


@pytest.fixture(scope="session")
def two_builds(tmp_path_factory):
    """The whole paper built twice, in two folders, PDF included (shared by the test files)."""
    roots = []
    for name in ("first", "second"):
        root = checkout(tmp_path_factory.mktemp(name) / "piperobot")
        (root / "always.yaml").write_text(ALWAYS)
        result = snakemake(root, "--configfile", "always.yaml")
        (root / "build-output.txt").write_text(result.stdout + result.stderr)
        roots.append(root)
    return roots
