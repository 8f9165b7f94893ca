"""The table of stored samples shared by the simulations and the exact solution."""

from __future__ import annotations

import numpy as np
import pandas as pd

from piperobot.config import ModelParams
from piperobot.numerics.model import forcing

#: Stored columns, in order (spec section 4).
COLUMNS = ("t", "x", "v", "a", "va", "P", "coef", "crossing")


def samples_frame(p: ModelParams, t, x, v, a, coef, crossing) -> pd.DataFrame:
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
    pandas.DataFrame
        Columns :data:`COLUMNS`, float64 except the bool ``crossing``.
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
    # the dict sets the column order; a columns= argument would make pandas
    # reindex, which doubles the cost of a frame
    return pd.DataFrame(
        dict(zip(COLUMNS, values, strict=True)),
        copy=False,  # no block consolidation: the frame shares the arrays given
    )
