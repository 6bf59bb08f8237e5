"""Running the kernel: one engagement with its time series, or a batch of them (numba
``prange`` over the samples) for Monte Carlo and design maps."""

from __future__ import annotations

import numpy as np
from numba import prange

from ...compiled import njit
from .inputs import EngagementSetup
from .kernel import N_ACC, N_DIAG, N_SUM, run

__all__ = ["run_one", "run_batch", "tolerances", "MAX_STEPS", "MAX_EVENTS", "LOG_SIZE"]

MAX_STEPS = 2_000_000
MAX_EVENTS = 20_000
LOG_SIZE = 4096


def tolerances(setup: EngagementSetup, rtol: float | None = None):
    """Relative tolerance and absolute tolerances per state (rad, rad/s, m, m/s)."""
    rtol = float(setup.info["rtol"] if rtol is None else rtol)
    n = setup.n
    N = n + 3
    atol = np.empty(2 * N + N_ACC)
    atol[:N] = 1e-3 * rtol          # angles, rad
    atol[n + 2] = 1e-6 * rtol       # sleeve, m
    atol[N:2 * N] = 1e-1 * rtol     # speeds, rad/s
    atol[N + n + 2] = 1e-4 * rtol   # sleeve speed, m/s
    atol[2 * N:] = 1.0
    return rtol, atol


def run_one(setup: EngagementSetup, sample_interval: float | None = None,
            rtol: float | None = None):
    """Run one engagement; returns ``(status, summary, t, Y, D, log_phase, log_t)``."""
    rtol, atol = tolerances(setup, rtol)
    y = setup.y0.copy()
    tlim = float(setup.pr[25])
    if sample_interval:
        t_out = np.arange(0.0, tlim + 0.5 * sample_interval, sample_interval)
    else:
        t_out = np.zeros(0)
    Y = np.zeros((t_out.size, y.size))
    D = np.zeros((t_out.size, N_DIAG))
    log_ph = np.zeros(LOG_SIZE, dtype=np.int64)
    log_t = np.zeros(LOG_SIZE)
    sm = np.zeros(N_SUM)
    status, n_out, n_log = run(y, setup.pr, setup.Minv, setup.J, setup.K, setup.C, setup.ge,
                               setup.gv, setup.orders, setup.amps, setup.phases,
                               setup.actuator.time_s, setup.actuator.force_n, setup.i4, rtol,
                               atol, t_out, Y, D, log_ph, log_t, sm, MAX_STEPS, MAX_EVENTS,
                               setup.lw, setup.dl)
    return (int(status), sm, t_out[:n_out], Y[:n_out], D[:n_out], log_ph[:n_log],
            log_t[:n_log], y)


@njit(parallel=True, cache=True)
def _batch(Y0, PR, PH, Minv, J, K, C, ge, gv, orders, amps, at, af, i4, rtol, atol, SM, lw,
           dl):
    S = Y0.shape[0]
    for s in prange(S):
        y = Y0[s].copy()
        t_out = np.zeros(0)
        y_out = np.zeros((0, y.shape[0]))
        d_out = np.zeros((0, N_DIAG))
        log_ph = np.zeros(1, dtype=np.int64)
        log_t = np.zeros(1)
        sm = np.zeros(N_SUM)
        run(y, PR[s], Minv, J, K, C, ge, gv, orders, amps, PH[s], at, af, i4, rtol, atol,
            t_out, y_out, d_out, log_ph, log_t, sm, 2_000_000, 20_000, lw, dl)
        for k in range(N_SUM):
            SM[s, k] = sm[k]


def run_batch(setups: list[EngagementSetup], rtol: float | None = None) -> np.ndarray:
    """Summaries (shape ``(len(setups), N_SUM)``) of engagements that share one powertrain
    and mechanism and differ in start state, phases and dog offset (a Monte Carlo)."""
    base = setups[0]
    rtol, atol = tolerances(base, rtol)
    Y0 = np.stack([s.y0 for s in setups])
    PR = np.stack([s.pr for s in setups])
    PH = np.stack([s.phases for s in setups]) if base.phases.size else np.zeros(
        (len(setups), 0))
    SM = np.zeros((len(setups), N_SUM))
    import numba

    from ...limits import usable_cores

    # numba's threads, at most the cores this work may use (one beside the report's
    # workers, dctvib.limits.one_core); every sample is independent of the others
    before = numba.get_num_threads()
    numba.set_num_threads(max(1, min(before, usable_cores())))
    try:
        _batch(Y0, PR, PH, base.Minv, base.J, base.K, base.C, base.ge, base.gv, base.orders,
               base.amps, base.actuator.time_s, base.actuator.force_n, base.i4, rtol, atol,
               SM, base.lw, base.dl)
    finally:
        numba.set_num_threads(before)
    return SM
