"""Eqs (1)-(2) integrated by SUNDIALS CVODE (scikit-sundae), with a root function on v.

The strongest peer of the work-precision study
(:mod:`piperobot.studies.workprecision`): CVODE's variable-order Adams or BDF
methods, each segment ending at a root of v and restarting with the
coefficient of law (4), as :func:`piperobot.numerics.ivp.ivp_solve` does for
``solve_ivp``. scikit-sundae is imported only when :func:`cvode_solve` runs.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from piperobot.config import ModelParams
from piperobot.numerics.ivp import IvpRun, segment_coefficient
from piperobot.numerics.model import forcing

#: CVODE's linear multistep methods, by the name the study gives them.
CVODE_METHODS = ("Adams", "BDF")


@dataclass(frozen=True)
class CvodeSegment:
    """One segment of a CVODE run, replayed to evaluate CVODE's own interpolant.

    CVODE keeps no dense output after a solve; asked for output times in
    its normal mode it steps as before and interpolates its Nordsieck history
    there. Calling a segment at times runs the segment again from its start,
    with the same tolerances, stop time and root function, and returns
    (x, v) at those times, shape (2, n).
    """

    t_min: float
    t_max: float
    y0: tuple[float, float]
    coefficient: float
    t_end: float
    params: ModelParams
    method: str
    rtol: float
    atol: float

    def __call__(self, times: np.ndarray) -> np.ndarray:
        """Return (x, v) at ``times`` from CVODE's interpolant, shape (2, n).

        The first step is taken as the original run took it (one step
        toward the end time, which bounds CVODE's first step size); every
        later time is then asked in CVODE's normal mode, which interpolates
        within the last step or steps on as before.
        """
        times = np.asarray(times, dtype=float)
        solver = _solver(self.params, self.method, self.rtol, self.atol, self.coefficient, None)
        solver.init_step(self.t_min, np.array(self.y0))
        solver.step(self.t_end, method="onestep", tstop=self.t_end)
        out = np.empty((2, times.size))
        for k in np.argsort(times, kind="stable"):
            t = float(times[k])
            if t <= self.t_min:
                out[:, k] = self.y0
            else:
                out[:, k] = solver.step(min(t, self.t_max), method="normal", tstop=self.t_end).y
        return out


def cvode_solve(p: ModelParams, t_end: float, method: str, rtol: float, atol: float) -> IvpRun:
    """Integrate eqs (1)-(2) on ``[0, t_end]`` with CVODE, restarting at each root of v.

    Each segment holds one coefficient, chosen from the state at its start by
    :func:`piperobot.numerics.ivp.segment_coefficient` (law (4); at rest with no
    acceleration, the sign of the forcing's derivative), and ends at a root
    of v, where the next starts from CVODE's state with v set to exactly 0.
    CVODE does not report a root at the initial time of an integration, so
    a restart at v = 0 needs no special case.

    Parameters
    ----------
    p : ModelParams
        Model and initial state.
    t_end : float
        End time (at least one period, for the drift).
    method : str
        ``Adams`` or ``BDF`` (:data:`CVODE_METHODS`).
    rtol, atol : float
        CVODE's tolerances.

    Returns
    -------
    IvpRun
        Step points, drift, switches and counts as for ``solve_ivp``:
        ``nfev`` and ``njev`` as CVODE reports them (its right-hand-side
        calls, and Jacobian evaluations by finite differences, whose calls
        ``nfev`` leaves out), ``nlu`` 0 (not reported),
        ``n_event_calls`` the root-function calls and ``rhs_calls`` every
        right-hand-side call, both counted; ``dense`` replays each segment
        (:class:`CvodeSegment`).

    Raises
    ------
    RuntimeError
        When CVODE fails, or a root makes no progress.
    """
    counts = {"rhs": 0, "event": 0}
    t0, y0 = 0.0, (p.x0, p.v0)
    pieces: list[tuple[np.ndarray, np.ndarray]] = []
    segments: list[CvodeSegment] = []
    switches: list[float] = []
    coefficients: list[float] = []
    nfev = njev = 0
    while True:
        coefficient = segment_coefficient(p, t0, y0[1])
        coefficients.append(coefficient)
        solver = _solver(p, method, rtol, atol, coefficient, counts)
        result = solver.solve(np.array([t0, t_end]), np.array(y0))
        if not result.success:
            raise RuntimeError(
                f"CVODE {method} failed at t = {result.t[-1]:.6g}: {result.message}"
            )
        nfev, njev = nfev + int(result.nfev), njev + int(result.njev)
        t, y = np.asarray(result.t), np.asarray(result.y)
        pieces.append((t, y))
        stopped = result.t_events is not None and len(result.t_events) > 0
        t_stop = float(result.t_events[-1]) if stopped else t_end
        segments.append(CvodeSegment(t0, t_stop, y0, coefficient, t_end, p, method, rtol, atol))
        if not stopped or t_stop >= t_end:
            break
        if not t_stop > t0:
            raise RuntimeError(f"CVODE {method}: the root at t = {t0:.6g} makes no progress")
        switches.append(t_stop)
        t0, y0 = t_stop, (float(result.y_events[-1][0]), 0.0)

    t = np.concatenate([pieces[0][0]] + [seg_t[1:] for seg_t, _ in pieces[1:]])
    y = np.concatenate([pieces[0][1]] + [seg_y[1:] for _, seg_y in pieces[1:]])
    t_back = t[-1] - p.period
    back = next(s for s in segments if s.t_min <= t_back <= s.t_max)
    return IvpRun(
        t=t,
        x=y[:, 0],
        v=y[:, 1],
        drift=float(y[-1, 0] - back(np.array([t_back]))[0][0]),
        switches=np.array(switches),
        segment_coefficients=np.array(coefficients),
        nfev=nfev,
        njev=njev,
        nlu=0,
        n_event_calls=counts["event"],
        rhs_calls=counts["rhs"],
        dense=tuple(segments),
    )


def _solver(
    p: ModelParams, method: str, rtol: float, atol: float, coefficient: float, counts: dict | None
):
    """Make a CVODE solver of one segment: constant coefficient, a root function on v.

    ``counts`` (when given) counts the calls of the right-hand side and of
    the root function.
    """
    from sksundae.cvode import CVODE

    def rhs(t, y, yp):
        if counts is not None:
            counts["rhs"] += 1
        yp[0] = y[1]
        yp[1] = float(forcing(p, t)) - coefficient * y[1]

    def at_rest(t, y, events):
        if counts is not None:
            counts["event"] += 1
        events[0] = y[1]

    at_rest.terminal = [True]  # type: ignore[attr-defined]
    at_rest.direction = [0]  # type: ignore[attr-defined]
    return CVODE(
        rhs,
        method=method,
        rtol=rtol,
        atol=atol,
        eventsfn=at_rest,
        num_events=1,
        max_num_steps=100_000,
    )
