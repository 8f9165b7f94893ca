"""Simulations of a vibration-driven pipe robot with sign-dependent viscous friction.

The model is x'' + 2h x' = f sin(w t) with 2h = 2 h2 for x' > 0 and 2 h1
otherwise (Ragulskis et al., BALTRIB'2022, doi 10.15544/baltrib.2022.8).

The names below load their module on first use, so that ``import piperobot``
(and the ``piperobot`` command, which installs its Ctrl-C handler first)
costs nothing until numpy and pandas are needed.
"""

# The first lines install the Ctrl-C handler of the command, and import only
# modules the interpreter has loaded already: `from __future__` would import
# a module first, and `signal` runs enum's Python code for 15 ms, windows in
# which Ctrl-C would show this file in a traceback. _signal is signal's C half.
import _signal  # type: ignore[import-not-found]  # no stub; CPython has it
import os
import sys

if os.path.basename(getattr(sys.modules.get("__main__"), "__file__", "") or "") == "piperobot":
    # started as the `piperobot` command: Ctrl-C before main() takes over
    # (while the modules load) ends it quietly with the status main() gives
    _signal.signal(_signal.SIGINT, lambda signum, frame: os._exit(130))

import importlib  # noqa: E402

#: The public API: module -> names it defines (read by :mod:`piperobot.imports` too).
EXPORTS = {
    "piperobot.config": ("Case", "ExactRun", "ModelParams"),
    "piperobot.io": ("read_samples", "write_samples"),
    "piperobot.metrics": ("METRIC_NAMES", "compute_metrics"),
    "piperobot.numerics.batch": ("drift_last_period_batch", "simulate_batch"),
    "piperobot.numerics.exact": ("ExactSolution", "exact_samples", "solve_exact"),
    "piperobot.numerics.methods": ("simulate",),
    "piperobot.numerics.samples": ("COLUMNS",),
    "piperobot.numerics.steady": (
        "drift_exact_last_period",
        "drift_steady_exact",
        "exact_drifts",
        "exact_drifts_batch",
    ),
}
_HOME = {name: module for module, names in EXPORTS.items() for name in names}
__all__ = sorted(_HOME)


def __getattr__(name: str) -> object:
    if name not in _HOME:
        raise AttributeError(f"module 'piperobot' has no attribute {name!r}")
    value = getattr(importlib.import_module(_HOME[name]), name)
    globals()[name] = value  # later lookups skip this function
    return value


def __dir__() -> list[str]:
    return sorted([*globals(), *__all__])
