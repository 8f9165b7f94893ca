import pytest

from piperobot.config import ModelParams


@pytest.fixture
def paper_params() -> ModelParams:
    return ModelParams()
