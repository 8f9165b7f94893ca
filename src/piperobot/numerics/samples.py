"""The table of stored samples shared by the simulations and the exact solution."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from piperobot.config import ModelParams
from piperobot.numerics.model import forcing

if TYPE_CHECKING:
    # imported where a frame is built: a command that only writes samples starts without it
    import pandas as pd

#: Stored columns, in order (spec section 4).
COLUMNS = ("t", "x", "v", "a", "va", "P", "coef", "crossing")


def sample_columns(p: ModelParams, t, x, v, a, coef, crossing) -> dict[str, np.ndarray]:
    """Assemble stored samples with the derived columns ``va`` and ``P``.

    Parameters
    ----------
    p : ModelParams
        The model, for the forcing in P = f sin(w t) - a.
    t, x, v, a, coef : array_like of float, shape (n,)
        Per-sample values.
    crossing : array_like of bool, shape (n,)
        Flags of inserted zero-velocity points.

    Returns
    -------
    dict of str to ndarray
        Columns :data:`COLUMNS`, in that order, float64 except the bool
        ``crossing``.
    """
    t = np.asarray(t, dtype=np.float64)
    a = np.asarray(a, dtype=np.float64)
    v = np.asarray(v, dtype=np.float64)
    values = (
        t,
        np.asarray(x, dtype=np.float64),
        v,
        a,
        v * a,
        forcing(p, t) - a,
        np.asarray(coef, dtype=np.float64),
        np.asarray(crossing, dtype=bool),
    )
    return dict(zip(COLUMNS, values, strict=True))


def as_frame(columns: dict[str, np.ndarray]) -> pd.DataFrame:
    """Return sample columns as a frame that shares their arrays."""
    import pandas as pd

    # the dict sets the column order; a columns= argument would make pandas
    # reindex, which doubles the cost of a frame
    return pd.DataFrame(columns, copy=False)  # no block consolidation, no copy


def samples_frame(p: ModelParams, t, x, v, a, coef, crossing) -> pd.DataFrame:
    """:func:`sample_columns` as a frame (:func:`as_frame`)."""
    return as_frame(sample_columns(p, t, x, v, a, coef, crossing))
