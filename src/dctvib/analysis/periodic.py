"""Multi-harmonic periodic signals: evaluation on a time grid and exact peak-to-peak.

A steady-state response to the engine orders (Eq. 19) is a sum of sinusoids,

    y(t) = Im( sum_k Y_k exp(i w_k t) ),

with complex amplitudes ``Y_k`` and frequencies ``w_k`` (rad/s). Its time
derivatives multiply ``Y_k`` by ``i w_k``. The peak-to-peak value over one
fundamental period is found on a fine grid and then polished by Newton steps
on ``y'(t) = 0`` with the analytic derivatives, so it is exact to round-off
rather than to the grid spacing.
"""

from __future__ import annotations

import numpy as np

__all__ = ["evaluate", "peak_to_peak"]

#: Upper bound on the number of complex numbers held at once by the grid search.
_CHUNK_ELEMENTS = 2_000_000


def evaluate(Y: np.ndarray, w: np.ndarray, t: np.ndarray) -> np.ndarray:
    """``Im(sum_k Y_k exp(i w_k t))`` at the times ``t``.

    Parameters
    ----------
    Y : ndarray, shape (..., K, n), complex
        Amplitudes per order and channel (e.g. rad per DOF).
    w : ndarray, shape (..., K)
        Frequencies, rad/s.
    t : ndarray, shape (..., P)
        Times, s.

    Returns
    -------
    ndarray, shape (..., P, n)
        The signal, in the unit of ``Y``.
    """
    phase = np.exp(1j * t[..., :, None] * w[..., None, :])
    return (phase @ Y).imag


def _value_at(Y, w, t, deriv=0):
    """Signal (or its ``deriv``-th derivative) of every channel at its own time.

    Y (N, K, n), w (N, K), t (N, n) -> (N, n).
    """
    fac = (1j * w) ** deriv
    e = np.exp(1j * w[:, :, None] * t[:, None, :])
    return (Y * (fac[:, :, None] * e)).sum(axis=1).imag


def peak_to_peak(Y: np.ndarray, w: np.ndarray, period: np.ndarray,
                 points_per_cycle: int = 32, newton_steps: int = 4) -> np.ndarray:
    """Peak-to-peak value ``max y - min y`` over one period of a periodic signal.

    Parameters
    ----------
    Y : ndarray, shape (..., K, n), complex
        Amplitudes (padding entries must be 0).
    w : ndarray, shape (..., K)
        Frequencies, rad/s; every ``w_k * period`` is a multiple of ``2 pi``.
    period : ndarray, shape (...)
        The fundamental period, s (> 0).
    points_per_cycle : int
        Grid points per cycle of the highest frequency (at least 256 per period).
    newton_steps : int
        Newton iterations on ``y' = 0`` from the best grid point, each step kept
        within one grid spacing.

    Returns
    -------
    ndarray, shape (..., n)
        Peak-to-peak value in the unit of ``Y``.
    """
    Y = np.asarray(Y)
    batch = Y.shape[:-2]
    K, n = Y.shape[-2:]
    Yf = np.broadcast_to(Y, batch + (K, n)).reshape(-1, K, n)
    wf = np.broadcast_to(w, batch + (K,)).reshape(-1, K)
    Tf = np.broadcast_to(period, batch).reshape(-1)
    N = Yf.shape[0]
    if N == 0:
        return np.zeros(batch + (n,))
    cycles = np.max(np.abs(wf) * Tf[:, None], axis=1) / (2 * np.pi)
    M = int(max(256, points_per_cycle * np.ceil(np.max(cycles) + 1e-9)))
    frac = np.arange(M) / M
    out = np.empty((N, n))
    step = max(1, _CHUNK_ELEMENTS // (M * max(K, n)))
    for s in range(0, N, step):  # chunks bound the memory; each chunk is vectorised
        sl = slice(s, min(N, s + step))
        y, ww, T = Yf[sl], wf[sl], Tf[sl]
        t = T[:, None] * frac[None, :]
        x = evaluate(y, ww, t)  # (c, M, n)
        dt = T / M
        ext = []
        for sign, arg in ((1.0, np.argmax), (-1.0, np.argmin)):
            i = arg(x, axis=1)  # (c, n)
            best = np.take_along_axis(x, i[:, None, :], axis=1)[:, 0, :]
            t0 = t[np.arange(len(T))[:, None], i]
            tk = t0.copy()
            for _ in range(newton_steps):
                d1 = _value_at(y, ww, tk, 1)
                d2 = _value_at(y, ww, tk, 2)
                ok = sign * d2 < 0
                dtk = np.where(ok, -d1 / np.where(ok, d2, 1.0), 0.0)
                tk = np.clip(tk + dtk, t0 - dt[:, None], t0 + dt[:, None])
            val = _value_at(y, ww, tk, 0)
            ext.append(np.maximum(sign * best, sign * val) * sign)
        out[sl] = ext[0] - ext[1]
    return out.reshape(batch + (n,))
