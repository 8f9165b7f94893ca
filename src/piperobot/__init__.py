"""Simulations of a vibration-driven pipe robot with sign-dependent viscous friction.

The model is x'' + 2h x' = f sin(w t) with 2h = 2 h2 for x' > 0 and 2 h1
otherwise (Ragulskis et al., BALTRIB'2022, doi 10.15544/baltrib.2022.8).
"""

from piperobot.batch import drift_last_period_batch, simulate_batch
from piperobot.config import Case, ExactRun, ModelParams
from piperobot.exact import ExactSolution, exact_samples, solve_exact
from piperobot.io import read_samples, write_samples
from piperobot.methods import simulate
from piperobot.metrics import METRIC_NAMES, compute_metrics
from piperobot.samples import COLUMNS
from piperobot.steady import drift_exact_last_period, drift_steady_exact, exact_drifts

__all__ = [
    "COLUMNS",
    "METRIC_NAMES",
    "Case",
    "ExactRun",
    "ExactSolution",
    "ModelParams",
    "compute_metrics",
    "drift_exact_last_period",
    "drift_last_period_batch",
    "drift_steady_exact",
    "exact_drifts",
    "exact_samples",
    "read_samples",
    "simulate",
    "simulate_batch",
    "solve_exact",
    "write_samples",
]
