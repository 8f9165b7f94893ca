"""The lines a validation error gives, for tests of the models and of their phrasing."""

import pytest
from pydantic import ValidationError

from piperobot.config_errors import format_validation_error


def validation_message(model, values) -> str:
    """Validate ``values`` with ``model``, which must refuse them; return the lines."""
    with pytest.raises(ValidationError) as info:
        model.model_validate(values)
    return format_validation_error(info.value, model)
