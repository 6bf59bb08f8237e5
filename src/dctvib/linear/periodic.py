"""Multi-harmonic periodic signals: evaluation on a time grid and exact peak-to-peak.

A steady-state response to the engine orders (Eq. 19) is a sum of sinusoids,

    y(t) = Im( sum_k Y_k exp(i w_k t) ),

with complex amplitudes ``Y_k`` and frequencies ``w_k`` (rad/s). Its time
derivatives multiply ``Y_k`` by ``i w_k``. When every ``w_k`` is a whole multiple
``m_k`` of the fundamental ``2 pi / T`` (always so for the engine orders, Eq. 15), ``y``
is a trigonometric polynomial of degree ``M = max m_k`` in ``theta = 2 pi t / T`` and its
extremes are found by :func:`trig_peak_to_peak`: a coarse grid of ``8 M`` points (one
batched inverse real FFT per chunk of signals), then safeguarded Newton steps on
``y'(theta) = 0`` from the best grid point, and from every other grid maximum that the
grid's error bound cannot rule out. The result is exact to round-off at a cost of the
order of the steady-state solve itself. Other frequency sets fall back to a fine grid
polished by Newton steps (:func:`peak_to_peak_grid`).
"""

from __future__ import annotations

import numpy as np

__all__ = ["evaluate", "peak_to_peak", "peak_to_peak_grid", "trig_peak_to_peak",
           "trig_extremes", "extremes", "harmonic_numbers"]

#: Upper bound on the number of real numbers held at once by a grid search.
_CHUNK_ELEMENTS = 2_000_000

#: Grid points per unit of the highest harmonic number in :func:`trig_peak_to_peak`.
GRID_PER_HARMONIC = 8

#: Up to this many harmonics :func:`_powers_eval` loops over them, beyond it vectorises.
_LOOP_HARMONICS = 16

#: Newton iterations at most (flat-topped extremes converge only linearly).
_MAX_NEWTON = 60

_TWO_PI = 2.0 * np.pi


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


def _powers_eval(a: np.ndarray, theta: np.ndarray):
    """Value, first and second derivative of ``Re sum_m a_m e^{i m theta}``.

    a (c, M+1) complex, theta (c,) -> three arrays (c,). ``z^m`` by repeated
    multiplication. Up to :data:`_LOOP_HARMONICS` harmonics a loop over them (cheapest for
    many rows); beyond, a cumulative product along the harmonics and one product per
    derivative, rows in blocks of at most :data:`_CHUNK_ELEMENTS` / 4 coefficients (no
    Python loop over hundreds of harmonics). The choice depends on M alone, so each row's
    arithmetic does not depend on the other rows (batched results equal single ones).
    """
    c, M1 = a.shape
    z = np.exp(1j * theta)
    if M1 - 1 <= _LOOP_HARMONICS:
        zm = z
        t = a[:, 1] * z
        s0 = a[:, 0] + t
        s1 = t
        s2 = t.copy()
        for m in range(2, M1):
            zm = zm * z
            t = a[:, m] * zm
            s0 += t
            s1 = s1 + m * t
            s2 += (m * m) * t
        return s0.real, -s1.imag, -s2.real
    m = np.arange(M1, dtype=float)
    m2 = m * m
    v, d1, d2 = np.empty(c), np.empty(c), np.empty(c)
    step = max(1, _CHUNK_ELEMENTS // (4 * M1))
    for s in range(0, c, step):
        rows = slice(s, s + step)
        zm = np.empty((z[rows].size, M1), dtype=complex)
        zm[:, 0] = 1.0
        zm[:, 1:] = z[rows, None]
        np.cumprod(zm[:, 1:], axis=1, out=zm[:, 1:])
        t = a[rows] * zm
        v[rows] = t.sum(axis=1).real
        d1[rows] = -(t.imag * m).sum(axis=1)  # per-row sums: independent of the batch
        d2[rows] = -(t.real * m2).sum(axis=1)
    return v, d1, d2


def _newton(a, theta, th0, sign, h, scale):
    """Safeguarded Newton on ``d/dtheta (sign x) = 0`` for the angles ``theta`` (c,).

    a (c, M+1) coefficients, th0 (c,) the start (steps stay within ``h`` of it), sign (c,)
    +1 for a maximum and -1 for a minimum, scale (c,) a bound of ``|x|``. Where the
    curvature has the wrong sign the step goes uphill by ``h / 2``. Returns the best value
    of ``sign * x`` met (c,): never above the true extreme, equal to it to round-off once
    converged (the value is stationary at an extreme, so its error is quadratic or better
    in the angle). A row stops once the next step would change its value by less than
    round-off; flat-topped extremes (converging linearly) iterate longest, on their rows
    alone.
    """
    v, d1, d2 = _powers_eval(a, theta)
    best = sign * v
    idx = None  # rows still iterating (None: all)
    tol = 1e-16 * scale
    for _ in range(_MAX_NEWTON):
        sd1, sd2 = sign * d1, sign * d2
        newton = sd2 < 0
        step = np.where(newton, -sd1 / np.where(newton, sd2, -1.0),
                        np.copysign(0.5 * h, sd1))
        # converged where the step's predicted change of the value is below round-off
        live = ~(newton & (np.abs(sd1 * step) <= tol))
        if not live.all():
            if not live.any():
                break
            idx = np.nonzero(live)[0] if idx is None else idx[live]
            a, theta, th0, tol, step = a[live], theta[live], th0[live], tol[live], step[live]
            sign = sign[live]
        theta = np.clip(theta + step, th0 - h, th0 + h)
        v, d1, d2 = _powers_eval(a, theta)
        if idx is None:
            np.maximum(best, sign * v, out=best)
        else:
            best[idx] = np.maximum(best[idx], sign * v)
    return best


def _extremes(a, x, h, scale, bound):
    """Largest and smallest value (c,), (c,) of ``x(theta)`` for coefficients a (c, M+1)
    with grid samples x (c, P) at ``theta = p h``."""
    c, P = x.shape
    rows = np.arange(c)
    i0 = np.concatenate([np.argmax(x, axis=1), np.argmin(x, axis=1)])  # (2c,)
    sign = np.repeat([1.0, -1.0], c)
    r2 = np.concatenate([rows, rows])
    y0 = sign * x[r2, i0]
    ym, yp = sign * x[r2, i0 - 1], sign * x[r2, (i0 + 1) % P]
    # vertex of the parabola through the three grid points: a start within O(h^3)
    den = ym - 2.0 * y0 + yp
    off = np.where(den < 0, 0.5 * (ym - yp) / np.where(den < 0, den, -1.0), 0.0)
    th0 = i0 * h
    a2 = np.concatenate([a, a])
    sc2 = np.concatenate([scale, scale])
    best = np.maximum(_newton(a2, th0 + np.clip(off, -0.5, 0.5) * h, th0, sign, h, sc2),
                      y0)
    # other discrete extremes that the grid cannot rule out: the grid point nearest the
    # true extreme lies within ``bound`` (half the largest curvature times (h/2)^2) of it
    r_hi, q_hi = np.nonzero(x >= (best[:c] - bound)[:, None])
    r_lo, q_lo = np.nonzero(x <= (bound - best[c:])[:, None])
    r = np.concatenate([r_hi, r_lo])
    q = np.concatenate([q_hi, q_lo])
    sg = np.concatenate([np.ones(r_hi.size), -np.ones(r_lo.size)])
    slot = r + np.where(sg > 0, 0, c)
    v = sg * x[r, q]
    keep = ((q != i0[slot]) & (v >= sg * x[r, q - 1]) & (v >= sg * x[r, (q + 1) % P]))
    if keep.any():
        r, q, sg, slot = r[keep], q[keep], sg[keep], slot[keep]
        vals = _newton(a[r], q * h, q * h, sg, h, scale[r])
        np.maximum.at(best, slot, vals)
    return best[:c], -best[c:]


def _grid(a: np.ndarray, P: int) -> np.ndarray:
    """``Re sum_{m=0}^{M} a_m e^{i m theta_p}`` at ``theta_p = 2 pi p / P`` (P > 2 M) for
    the rows of a (c, M+1), by one batched inverse real FFT: shape (c, P)."""
    c, M1 = a.shape
    b = np.zeros((c, P // 2 + 1), dtype=complex)
    b[:, :M1] = a * (0.5 * P)
    b[:, 0] = a[:, 0].real * P
    return np.fft.irfft(b, n=P, axis=1)


def trig_extremes(a: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Minimum and maximum of ``x(theta) = Re sum_{m=0}^{M} a_m e^{i m theta}`` over one
    period.

    Parameters
    ----------
    a : ndarray, shape (..., M+1), complex
        Coefficients of the harmonics 0..M (``a_0`` is the constant part).

    Returns
    -------
    (ndarray, ndarray), each of shape (...)
        ``min x`` and ``max x``, in the unit of ``a``; exact to round-off: a grid of
        ``8 M`` points (at least 16) and safeguarded Newton steps on ``x' = 0`` from the
        best grid point and from each other grid maximum within the grid's error bound
        of it, for the maximum and for the minimum.
    """
    a = np.asarray(a, dtype=complex)
    batch = a.shape[:-1]
    M = a.shape[-1] - 1
    af = a.reshape(-1, M + 1)
    N = af.shape[0]
    if N == 0 or M == 0:
        c0 = np.array(a[..., 0].real).reshape(batch)  # a constant: min = max = a_0
        return c0, c0.copy()
    from ..limits import check_memory

    P = max(16, GRID_PER_HARMONIC * M)
    # one chunk of grid rows (at least one row of P points) and its FFT's temporaries
    from ..limits import estimate_extremes_grid

    check_memory("harmonics", M, estimate_extremes_grid(N, M), "the signal (an engine's orders "
                 "over their fundamental order) spans too many harmonics for the exact "
                 "peak-to-peak: give fewer or commensurate orders")
    from ..limits import check_work, estimate_extremes_work

    check_work("harmonics", M, estimate_extremes_work(N, M), "the signal spans too many "
               "harmonics (or too many signals) for the exact peak-to-peak: give fewer")
    h = _TWO_PI / P
    m = np.arange(M + 1)
    lo_out, hi_out = np.empty(N), np.empty(N)
    step = max(1, _CHUNK_ELEMENTS // P)
    for s in range(0, N, step):  # chunks bound the memory; each chunk is vectorised
        c = af[s:s + step]
        x = _grid(c, P)  # (c, P)
        mag = np.abs(c)
        scale = mag.sum(axis=1)
        flat = mag[:, 1:].max(axis=1) == 0  # a constant: every grid point is an extreme
        if flat.any():
            lo_out[s:s + step][flat] = hi_out[s:s + step][flat] = c[flat, 0].real
            if flat.all():
                continue
            keep = ~flat
            idx = np.arange(s, min(s + step, N))[keep]
            c, x, mag, scale = c[keep], x[keep], mag[keep], scale[keep]
        else:
            idx = None
        bound = 0.5 * (mag * m**2).sum(axis=1) * (0.5 * h) ** 2 * (1 + 1e-9) + (
            1e-15 * scale)
        hi, lo = _extremes(c, x, h, scale, bound)
        if idx is None:
            lo_out[s:s + step], hi_out[s:s + step] = lo, np.maximum(hi, lo)
        else:
            lo_out[idx], hi_out[idx] = lo, np.maximum(hi, lo)
    return lo_out.reshape(batch), hi_out.reshape(batch)


def trig_peak_to_peak(a: np.ndarray) -> np.ndarray:
    """Peak-to-peak of ``x(theta) = Re sum_{m=0}^{M} a_m e^{i m theta}`` over one period.

    Parameters
    ----------
    a : ndarray, shape (..., M+1), complex
        Coefficients of the harmonics 0..M (the constant ``a_0`` does not matter).

    Returns
    -------
    ndarray, shape (...)
        ``max x - min x``, in the unit of ``a``; exact to round-off
        (:func:`trig_extremes`).
    """
    a = np.asarray(a, dtype=complex)
    if a.shape[-1] <= 1 or a.size == 0:
        return np.zeros(a.shape[:-1])
    lo, hi = trig_extremes(a)
    return np.maximum(hi - lo, 0.0)


def harmonic_numbers(w: np.ndarray, period: np.ndarray) -> np.ndarray | None:
    """Whole numbers ``m_k = w_k T / 2 pi`` (int array like ``w``) if every frequency is a
    whole multiple of the fundamental (to 1e-9), else None."""
    r = np.abs(np.asarray(w, float)) * (np.asarray(period, float)[..., None] / _TWO_PI)
    m = np.rint(r)
    if not (np.all(np.isfinite(r)) and np.all(np.abs(r - m) <= 1e-9 * np.maximum(1.0, m))):
        return None
    return m.astype(np.int64)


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
    points_per_cycle, newton_steps : int
        Only for frequencies that are not whole multiples of ``2 pi / period``: grid
        points per cycle of the highest frequency and Newton iterations
        (:func:`peak_to_peak_grid`).

    Returns
    -------
    ndarray, shape (..., n)
        Peak-to-peak value in the unit of ``Y``; exact to round-off.
    """
    Y, batch, n, wf, m = _harmonics_of(Y, w, period)
    if wf.shape[0] == 0:
        return np.zeros(batch + (n,))
    if m is None:
        return peak_to_peak_grid(Y, w, period, points_per_cycle, newton_steps)
    a = _trig_coefficients(Y, wf, m, batch)
    return trig_peak_to_peak(a).reshape(batch + (n,))


def _harmonics_of(Y, w, period):
    """``(Y, batch, n, w flat (N, K), harmonic numbers (N, K) or None)`` of a signal
    ``Y (..., K, n)`` with frequencies ``w (..., K)`` over ``period (...)``."""
    Y = np.asarray(Y)
    batch = Y.shape[:-2]
    K, n = Y.shape[-2:]
    wf = np.broadcast_to(w, batch + (K,)).reshape(-1, K)
    Tf = np.broadcast_to(period, batch).reshape(-1)
    m = harmonic_numbers(wf, Tf) if wf.shape[0] else None
    return Y, batch, n, wf, m


def _trig_coefficients(Y, wf, m, batch):
    """Coefficients a (N, n, M+1) of ``Re sum_m a_m e^{i m theta}`` equal to
    ``Im sum_k Y_k e^{i w_k t}`` (orders sharing a harmonic number summed)."""
    K, n = Y.shape[-2:]
    Yf = np.broadcast_to(Y, batch + (K, n)).reshape(-1, K, n)
    N = Yf.shape[0]
    M = int(m.max()) if m.size else 0
    # Im(Y e^{i m theta}) = Re(-i Y e^{i m theta}); sum the orders sharing a harmonic number
    a = np.zeros((N, n, M + 1), dtype=complex)
    rows = np.arange(N)
    neg = np.asarray(wf) < 0
    for k in range(K):  # over the few orders, not the variants
        yk = Yf[:, k, :]
        if neg[:, k].any():  # a negative frequency: Im(Y e^{-i m t}) = Im(-conj(Y) e^{i m t})
            yk = np.where(neg[:, k:k + 1], -np.conj(yk), yk)
        a[rows, :, m[:, k]] += -1j * yk
    return a


def extremes(Y: np.ndarray, w: np.ndarray, period: np.ndarray
             ) -> tuple[np.ndarray, np.ndarray]:
    """Minimum and maximum over one period of ``y(t) = Im sum_k Y_k exp(i w_k t)``.

    Parameters
    ----------
    Y, w, period
        As :func:`peak_to_peak` (every ``w_k * period`` a multiple of ``2 pi``).

    Returns
    -------
    (ndarray, ndarray), each of shape (..., n)
        ``min y`` and ``max y`` in the unit of ``Y``; exact to round-off
        (:func:`trig_extremes`).

    Raises
    ------
    ExcitationError
        If the frequencies are not whole multiples of ``2 pi / period``.
    """
    Y, batch, n, wf, m = _harmonics_of(Y, w, period)
    if wf.shape[0] == 0:
        return np.zeros(batch + (n,)), np.zeros(batch + (n,))
    if m is None:
        from ..errors import ExcitationError

        raise ExcitationError("the orders are not whole multiples of one fundamental: the "
                              "signal is not periodic", field="orders",
                              value=np.asarray(w).reshape(-1)[:4].tolist())
    a = _trig_coefficients(Y, wf, m, batch)
    lo, hi = trig_extremes(a)
    return lo.reshape(batch + (n,)), hi.reshape(batch + (n,))


def _value_at(Y, w, t, deriv=0):
    """Signal (or its ``deriv``-th derivative) of every channel at its own time.

    Y (N, K, n), w (N, K), t (N, n) -> (N, n).
    """
    fac = (1j * w) ** deriv
    e = np.exp(1j * w[:, :, None] * t[:, None, :])
    return (Y * (fac[:, :, None] * e)).sum(axis=1).imag


def peak_to_peak_grid(Y: np.ndarray, w: np.ndarray, period: np.ndarray,
                      points_per_cycle: int = 32, newton_steps: int = 4) -> np.ndarray:
    """Peak-to-peak over ``period`` on a fine grid polished by Newton steps on ``y' = 0``
    (any frequencies); shapes as :func:`peak_to_peak`."""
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
